// Nondeterministic automata with epsilon moves, built from expression trees (Thompson's
// construction) and determinised by subset construction. Private to the compiler.
#pragma once

#include "letter_set.h"

#include "lpe/automaton.h"

#include <vector>

namespace lpe::detail {

class Nfa {
public:
    struct Edge {
        int target;
        LetterSet letters;
    };
    /// A piece of automaton with one entry and one exit state.
    struct Fragment {
        int start;
        int accept;
    };

    explicit Nfa(std::size_t letter_count) : m_letters(letter_count) {}

    int add_state();
    void add_epsilon(int from, int to) { m_epsilon[from].push_back(to); }
    void add_edge(int from, int to, LetterSet letters) {
        m_edges[from].push_back({to, std::move(letters)});
    }
    std::size_t state_count() const { return m_edges.size(); }
    std::size_t letter_count() const { return m_letters; }

    /// Adds a copy of `dfa` (its live states only); the fragment's exit follows every accepting
    /// state.
    Fragment embed(const Dfa& dfa);

    /// The subset construction from `fragment`, or TooManyStates past `max_states`.
    Expected<Dfa> determinise(Fragment fragment, std::size_t max_states) const;

private:
    void close(std::vector<int>& states) const;
    std::size_t m_letters;
    std::vector<std::vector<Edge>> m_edges;
    std::vector<std::vector<int>> m_epsilon;
};

}  // namespace lpe::detail
