// Deterministic random streams: one PCG32 stream per (seed, pixel, sample index), so a pixel's
// value never depends on the thread count or the order in which tiles run.
#pragma once

#include <cstdint>

namespace lpe::render {

/// 64-bit mix (SplitMix64's finaliser), to turn (seed, pixel, sample) into a stream key.
constexpr std::uint64_t mix64(std::uint64_t z) {
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

/// PCG32 (O'Neill 2014), XSH-RR output. Draws are the stream's dimensions, in order.
class Rng {
public:
    Rng(std::uint64_t seed, std::uint64_t pixel, std::uint64_t sample) {
        const std::uint64_t key = mix64(seed ^ mix64(pixel * 0x9e3779b97f4a7c15ull + sample));
        m_increment = (mix64(key + 1) << 1u) | 1u;
        m_state = 0;
        next_u32();
        m_state += key;
        next_u32();
    }

    std::uint32_t next_u32() {
        const std::uint64_t old = m_state;
        m_state = old * 6364136223846793005ull + m_increment;
        const auto xorshifted = std::uint32_t(((old >> 18u) ^ old) >> 27u);
        const auto rot = std::uint32_t(old >> 59u);
        return (xorshifted >> rot) | (xorshifted << ((32u - rot) & 31u));
    }

    /// Uniform in [0, 1), never 1.
    float next() { return float(next_u32() >> 8) * 0x1p-24f; }

private:
    std::uint64_t m_state;
    std::uint64_t m_increment;
};

}  // namespace lpe::render
