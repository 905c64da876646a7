// Rounding a float to fewer mantissa bits on its bit pattern: adding just under half a unit of
// the last kept bit (plus one when that bit is odd, for ties to even) and clearing the bits
// below it. A carry out of the mantissa steps the exponent up, which is the correct result.
#include "lpe/log_precision.h"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>

namespace lpe {

namespace {

std::uint32_t bits_of(float f) {
    std::uint32_t v = 0;
    std::memcpy(&v, &f, sizeof v);
    return v;
}
float float_of(std::uint32_t v) {
    float f = 0;
    std::memcpy(&f, &v, sizeof f);
    return f;
}
// The position of the highest set bit of v > 0 (only subnormals need it, so a loop will do).
int highest_bit(std::uint32_t v) {
    int n = 0;
    while (v >>= 1) {
        ++n;
    }
    return n;
}

}  // namespace

float round_to_mantissa_bits(float value, int bits) {
    if (bits >= kFullMantissaBits) {
        return value;
    }
    bits = bits < 0 ? 0 : bits;
    const std::uint32_t word = bits_of(value);
    const std::uint32_t sign = word & 0x80000000u;
    std::uint32_t magnitude = word & 0x7FFFFFFFu;
    constexpr std::uint32_t kInfinity = 0x7F800000u, kSmallestNormal = 0x00800000u;
    if (magnitude >= kInfinity || magnitude == 0) {
        return value;
    }
    // A normal number has 24 significant bits and keeps bits + 1 of them. A subnormal has only
    // as many as its leading one allows, and keeps bits + 1 from there (the relative bound then
    // holds for it too).
    int drop = kFullMantissaBits - bits;
    if (magnitude < kSmallestNormal) {
        const int leading = highest_bit(magnitude);
        drop = leading - bits;
        if (drop <= 0) {
            return value;
        }
    }
    const std::uint32_t low = (std::uint32_t(1) << drop) - 1;
    const std::uint32_t odd = (magnitude >> drop) & 1u;
    magnitude = (magnitude + (low >> 1) + odd) & ~low;
    if (magnitude >= kInfinity) {
        magnitude = (kInfinity - 1) & ~low;  // the largest finite float with `bits` bits
    }
    return float_of(sign | magnitude);
}

double mantissa_rounding_bound(int bits) {
    return bits >= kFullMantissaBits ? 0.0 : std::ldexp(1.0, -(bits + 1));
}

std::string describe_log_precision(int bits) {
    if (bits >= kFullMantissaBits) {
        return "full float32 (23 mantissa bits)";
    }
    char bound[32];
    std::snprintf(bound, sizeof bound, "%.1e", mantissa_rounding_bound(bits));
    return "rounded to " + std::to_string(bits) + " mantissa bits: each sum within " + bound
           + " of its value (relative)";
}

}  // namespace lpe
