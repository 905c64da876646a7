// The random numbers of one camera sample. Each draw is a "dimension" of the sample: the pixel
// position, then per bounce the light choice, the point on the light, the lobe choice, the
// direction and Russian roulette, always in the same order.
//
// Two patterns:
// - sobol (default): padded Owen-scrambled Sobol points. Each dimension (1D or 2D) takes the
//   first one or two dimensions of the Sobol sequence at the sample index, shuffled and
//   scrambled by hashes of (seed, pixel, dimension) (Burley, "Practical Hash-based Owen
//   Scrambling", JCGT 2020; the hash is Vegdahl's improved Laine-Karras permutation, 2021).
//   Every 2D dimension is then a (0, m, 2)-net over any 2^m consecutive aligned samples, so
//   strata are filled evenly and error falls faster than with independent numbers, while the
//   scrambling keeps the estimate unbiased and the pixels' errors uncorrelated.
//   Only the first vertices' dimensions are drawn so (the integrator says when to stop, with
//   continue_independent()): after them, the numbers come from the sample's PCG32 stream.
// - independent: PCG32 numbers, one stream per (seed, pixel, sample index).
// Both depend only on (seed, pixel, sample index), never on threads, tiles or the sample range
// rendered, so --samples A:B splits add up to the single render.
#pragma once

#include "render/rng.h"

#include <cstdint>
#include <string>

namespace lpe::render {

enum class SamplerKind {
    Sobol,        ///< padded Owen-scrambled Sobol (low discrepancy)
    Independent,  ///< independent uniform numbers (PCG32)
};

/// Parses "sobol", "independent".
bool parse_sampler(const std::string& name, SamplerKind& out);
const char* sampler_name(SamplerKind kind);

namespace sobol_detail {

constexpr std::uint32_t reverse_bits(std::uint32_t x) {
    x = ((x >> 1) & 0x55555555u) | ((x & 0x55555555u) << 1);
    x = ((x >> 2) & 0x33333333u) | ((x & 0x33333333u) << 2);
    x = ((x >> 4) & 0x0f0f0f0fu) | ((x & 0x0f0f0f0fu) << 4);
    return __builtin_bswap32(x);
}

/// A random permutation of 32-bit words in which bit k changes only with the seed and bits
/// 0..k-1: applied to bit-reversed values it is an Owen scramble (each digit of the base-2
/// fraction is flipped by a hash of the digits before it): owen(x) = reverse(lk(reverse(x))).
/// Additions and multiplications carry only upwards, which keeps the lower bits in charge.
constexpr std::uint32_t laine_karras(std::uint32_t x, std::uint32_t seed) {
    x ^= x * 0x3d20adeau;
    x += seed;
    x *= (seed >> 16) | 1u;
    x ^= x * 0x05526c56u;
    x ^= x * 0x53a22864u;
    return x;
}

/// The second dimension of the Sobol sequence, bit-reversed: its generator matrix is Pascal's
/// triangle mod 2, column k being v_k = v_{k-1} ^ (v_{k-1} >> 1) with v_0 = 2^31. (The first
/// dimension is the van der Corput sequence, reverse_bits(index).) Looked up a byte of the
/// index at a time; index bits 24 and up only reach bits that to_unit() drops, before and
/// after an Owen scramble, so three bytes suffice.
struct SobolDimension1Table {
    std::uint32_t byte[3][256] = {};
    constexpr SobolDimension1Table() {
        std::uint32_t column[24] = {};
        std::uint32_t v = 0x80000000u;
        for (int k = 0; k < 24; ++k, v ^= v >> 1) {
            column[k] = reverse_bits(v);
        }
        for (int b = 0; b < 3; ++b) {
            for (std::uint32_t i = 0; i < 256; ++i) {
                for (int k = 0; k < 8; ++k) {
                    if (((i >> k) & 1u) != 0) {
                        byte[b][i] ^= column[8 * b + k];
                    }
                }
            }
        }
    }
};
inline constexpr SobolDimension1Table kSobolDimension1{};

constexpr std::uint32_t sobol_dimension_1_reversed(std::uint32_t index) {
    return kSobolDimension1.byte[0][index & 0xffu] ^ kSobolDimension1.byte[1][(index >> 8) & 0xffu]
           ^ kSobolDimension1.byte[2][(index >> 16) & 0xffu];
}

/// Each byte's bits reversed.
struct ReverseByteTable {
    std::uint8_t byte[256] = {};
    constexpr ReverseByteTable() {
        for (std::uint32_t i = 0; i < 256; ++i) {
            byte[i] = std::uint8_t(reverse_bits(i) >> 24);
        }
    }
};
inline constexpr ReverseByteTable kReverseByte{};

/// reverse_bits(x) >> 8: the 24 bits to_unit() keeps of a reversal, which come from x's low
/// three bytes only. Three table reads in place of the five-step swap of reverse_bits().
constexpr std::uint32_t reverse_low_24(std::uint32_t x) {
    return (std::uint32_t(kReverseByte.byte[x & 0xffu]) << 16)
           | (std::uint32_t(kReverseByte.byte[(x >> 8) & 0xffu]) << 8)
           | std::uint32_t(kReverseByte.byte[(x >> 16) & 0xffu]);
}

/// reverse_bits(x) & 0xffffff: the low 24 bits of a reversal, from x's high three bytes.
constexpr std::uint32_t reverse_high_24(std::uint32_t x) {
    return std::uint32_t(kReverseByte.byte[x >> 24])
           | (std::uint32_t(kReverseByte.byte[(x >> 16) & 0xffu]) << 8)
           | (std::uint32_t(kReverseByte.byte[(x >> 8) & 0xffu]) << 16);
}

constexpr std::uint32_t hash32(std::uint64_t x) {
    return std::uint32_t(mix64(x) >> 32);
}

/// [0, 1) from the top 24 bits, never 1.
constexpr float to_unit(std::uint32_t x) {
    return float(x >> 8) * 0x1p-24f;
}

}  // namespace sobol_detail

struct Sample2 {
    float u, v;
};

/// The random numbers of one sample of one pixel, drawn dimension by dimension.
class Sampler {
public:
    Sampler(SamplerKind kind, std::uint64_t seed, std::uint64_t pixel, std::uint64_t sample)
        : m_kind(kind),
          m_index_reversed(sobol_detail::reverse_bits(std::uint32_t(sample))),
          m_pixel_key(mix64(seed ^ mix64(pixel * 0x9e3779b97f4a7c15ull + 0x632be59bd9b4e019ull))),
          m_rng(seed, pixel, sample) {}

    /// The next dimension, one number in [0, 1).
    float next_1d() {
        if (m_kind == SamplerKind::Independent) {
            return m_rng.next();
        }
        using namespace sobol_detail;
        const std::uint32_t seed = next_dimension_seed();
        const std::uint32_t index = shuffled_index(seed);
        // The Owen scramble of reverse_bits(index) is reverse(laine_karras(reverse(reverse(index)))).
        return unit_of_reversal(laine_karras(index, seed ^ 0xa511e9b3u));
    }

    /// The next dimension, a point in [0, 1)^2.
    Sample2 next_2d() {
        if (m_kind == SamplerKind::Independent) {
            const float u = m_rng.next();
            return {u, m_rng.next()};
        }
        using namespace sobol_detail;
        const std::uint32_t seed = next_dimension_seed();
        const std::uint32_t index = shuffled_index(seed);
        return {
            unit_of_reversal(laine_karras(index, seed ^ 0xa511e9b3u)),
            unit_of_reversal(laine_karras(sobol_dimension_1_reversed(index), seed ^ 0x63d83595u))};
    }

    /// The dimensions drawn after this call are independent numbers, the first ones of this
    /// sample's PCG32 stream (those of SamplerKind::Independent), at about a tenth of the cost
    /// of a scrambled Sobol dimension. The dimensions drawn so far keep their Sobol points.
    void continue_independent() { m_kind = SamplerKind::Independent; }

private:
    // Only 24 bits of each value reach a sample: to_unit() keeps the top 24 bits of a
    // reversal, i.e. bits 0-23 of the scrambled value before it; laine_karras() computes bit k
    // from bits 0..k of its input, so those need bits 0-23 of the (shuffled) index only, and
    // sobol_dimension_1_reversed() reads no more either. So the index is kept to its low 24 bits
    // and each reversal computes only the 24 bits used: the same numbers, bit for bit, as with
    // full 32-bit reversals (sampler_test checks).

    /// The sample index, Owen-scrambled as a base-2 fraction: a permutation of every aligned
    /// block of 2^m indices, different for each dimension, which decorrelates the dimensions.
    /// Its low 24 bits (the rest is never used).
    std::uint32_t shuffled_index(std::uint32_t seed) const {
        return sobol_detail::reverse_high_24(sobol_detail::laine_karras(m_index_reversed, seed));
    }

    /// to_unit(reverse_bits(x)).
    static float unit_of_reversal(std::uint32_t x) {
        return float(sobol_detail::reverse_low_24(x)) * 0x1p-24f;
    }

    std::uint32_t next_dimension_seed() {
        return sobol_detail::hash32(m_pixel_key + 0xd1b54a32d192ed03ull * ++m_dimension);
    }

    SamplerKind m_kind;
    std::uint32_t m_index_reversed;
    std::uint32_t m_dimension = 0;
    std::uint64_t m_pixel_key;
    Rng m_rng;
};

}  // namespace lpe::render
