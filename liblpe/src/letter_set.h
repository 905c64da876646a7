// A set of letters of a small alphabet, as a bit vector (private to the compiler).
#pragma once

#include <cstdint>
#include <vector>

namespace lpe::detail {

class LetterSet {
public:
    explicit LetterSet(std::size_t size = 0) : m_size(size), m_words((size + 63) / 64, 0) {}

    void insert(std::size_t letter) { m_words[letter / 64] |= std::uint64_t(1) << (letter % 64); }
    bool contains(std::size_t letter) const { return (m_words[letter / 64] >> (letter % 64)) & 1u; }
    bool empty() const {
        for (std::uint64_t w : m_words) {
            if (w != 0) {
                return false;
            }
        }
        return true;
    }
    std::size_t size() const { return m_size; }

    /// Calls f(letter) for every member, in increasing order.
    template <typename F>
    void for_each(F&& f) const {
        for (std::size_t w = 0; w < m_words.size(); ++w) {
            std::uint64_t bits = m_words[w];
            while (bits != 0) {
                const int bit = __builtin_ctzll(bits);
                f(w * 64 + std::size_t(bit));
                bits &= bits - 1;
            }
        }
    }

private:
    std::size_t m_size;
    std::vector<std::uint64_t> m_words;
};

}  // namespace lpe::detail
