// Rounding a log's sums to fewer mantissa bits (lpe/log_precision.h): the result is the nearest
// float with that many bits, ties to even, within the stated relative bound for every finite
// value (subnormals, zeros, negatives and the largest floats included), never infinite, and a
// second rounding changes nothing.
#include "lpe/log_precision.h"

#include <gtest/gtest.h>

#include <cfenv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

namespace lpe {
namespace {

float from_bits(std::uint32_t bits) {
    float f = 0;
    std::memcpy(&f, &bits, sizeof f);
    return f;
}
std::uint32_t bits_of(float f) {
    std::uint32_t bits = 0;
    std::memcpy(&bits, &f, sizeof bits);
    return bits;
}

// The largest finite float with `bits` mantissa bits: (2 - 2^-bits) * 2^127.
double largest_with(int bits) {
    return (2.0 - std::ldexp(1.0, -bits)) * std::ldexp(1.0, 127);
}

// The same rounding in double arithmetic, from its definition: the nearest multiple of the
// value's unit in the last kept place (ties to even), clamped to the largest finite result.
double reference(float value, int bits) {
    const double x = value;
    if (x == 0) {
        return x;
    }
    const double unit = std::ldexp(1.0, std::ilogb(x) - bits);
    const double rounded = std::nearbyint(x / unit) * unit;  // the default mode: to nearest, even
    return std::abs(rounded) > largest_with(bits) ? std::copysign(largest_with(bits), x) : rounded;
}

// Finite floats of every exponent: random mantissas, ties (exactly half a unit below), the
// extremes of each binade, subnormals, zeros and their negatives.
std::vector<float> test_values(int bits) {
    std::vector<float> values = {0.0f,
                                 -0.0f,
                                 std::numeric_limits<float>::denorm_min(),
                                 std::numeric_limits<float>::min(),
                                 std::numeric_limits<float>::max(),
                                 -std::numeric_limits<float>::max(),
                                 1.0f,
                                 3.0f,
                                 1e30f};
    std::mt19937 random(1234u + unsigned(bits));
    std::uniform_int_distribution<std::uint32_t> mantissa(0, 0x7FFFFFu);
    const int drop = kFullMantissaBits - bits;
    for (std::uint32_t exponent = 0; exponent < 255; ++exponent) {
        const std::uint32_t base = exponent << 23;
        values.push_back(from_bits(base));
        values.push_back(from_bits(base | 0x7FFFFFu));
        if (drop > 0) {
            const std::uint32_t tie = std::uint32_t(1) << (drop - 1);
            values.push_back(from_bits(base | tie));  // a tie, kept bits even
            values.push_back(from_bits(base | (std::uint32_t(1) << drop) | tie));  // a tie, odd
        }
        for (int i = 0; i < 40; ++i) {
            const std::uint32_t word = base | mantissa(random);
            values.push_back(from_bits(word));
            values.push_back(-from_bits(word));
        }
    }
    return values;
}

TEST(LogPrecisionTest, RoundsToTheNearestFloatWithThatManyBitsWithinTheBound) {
    ASSERT_EQ(std::fegetround(), FE_TONEAREST);
    for (int bits = kMinMantissaBits; bits < kFullMantissaBits; ++bits) {
        const double bound = mantissa_rounding_bound(bits);
        EXPECT_EQ(bound, std::ldexp(1.0, -(bits + 1)));
        const std::uint32_t low = (std::uint32_t(1) << (kFullMantissaBits - bits)) - 1;
        std::size_t checked = 0;
        for (float x : test_values(bits)) {
            const float r = round_to_mantissa_bits(x, bits);
            ASSERT_TRUE(std::isfinite(r)) << x << " at " << bits << " bits";
            ASSERT_EQ(double(r), reference(x, bits)) << x << " at " << bits << " bits";
            ASSERT_EQ(std::signbit(r), std::signbit(x)) << x;
            // Within the bound, except a value whose nearest neighbour with `bits` bits would
            // be past float32's largest: it rounds down to the largest, within 2^-bits.
            const double error = std::abs(double(r) - double(x));
            const bool near_the_top = std::abs(double(x)) > largest_with(bits);
            ASSERT_LE(error, (near_the_top ? 2 * bound : bound) * std::abs(double(x)))
                << x << " at " << bits << " bits";
            ASSERT_EQ(round_to_mantissa_bits(r, bits), r) << "a second rounding changed " << x;
            // The bits rounded away are zeros in a normal result: what the codec packs.
            if (std::abs(r) >= std::numeric_limits<float>::min()) {
                ASSERT_EQ(bits_of(r) & low, 0u) << x;
            }
            ++checked;
        }
        EXPECT_GT(checked, 20000u);
    }
}

TEST(LogPrecisionTest, FullPrecisionAndNonFiniteValuesAreUnchanged) {
    for (float x : test_values(kFullMantissaBits)) {
        EXPECT_EQ(bits_of(round_to_mantissa_bits(x, kFullMantissaBits)), bits_of(x));
    }
    EXPECT_EQ(mantissa_rounding_bound(kFullMantissaBits), 0.0);
    EXPECT_TRUE(std::isinf(round_to_mantissa_bits(std::numeric_limits<float>::infinity(), 10)));
    EXPECT_TRUE(std::isnan(round_to_mantissa_bits(std::numeric_limits<float>::quiet_NaN(), 10)));
}

TEST(LogPrecisionTest, ASumOfRoundedEntriesStaysWithinTheBoundOfTheirSum) {
    // A pixel is the sum of its entries; each rounded sum is within 2^-(bits+1) of its value, so
    // for the non-negative sums a render records their sum is too. Entries spread over twelve
    // decades, as a pixel's paths are.
    std::mt19937 random(7);
    std::lognormal_distribution<float> entry(-4.0f, 3.0f);
    for (int bits : {1, 7, 10, 12, 16, 22}) {
        double exact = 0, rounded = 0;
        for (int i = 0; i < 100000; ++i) {
            const float x = entry(random);
            exact += x;
            rounded += round_to_mantissa_bits(x, bits);
        }
        EXPECT_LE(std::abs(rounded - exact), mantissa_rounding_bound(bits) * exact) << bits;
        EXPECT_GT(std::abs(rounded - exact), 0.0) << bits;
    }
}

TEST(LogPrecisionTest, ReportsSayThePrecision) {
    EXPECT_EQ(describe_log_precision(23), "full float32 (23 mantissa bits)");
    EXPECT_EQ(describe_log_precision(12),
              "rounded to 12 mantissa bits: each sum within 1.2e-04 of its value (relative)");
}

}  // namespace
}  // namespace lpe
