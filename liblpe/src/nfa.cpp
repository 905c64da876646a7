// Thompson automata: state bookkeeping, embedding a DFA, and the subset construction.
#include "nfa.h"

#include <algorithm>
#include <deque>
#include <map>

namespace lpe::detail {

int Nfa::add_state() {
    m_edges.emplace_back();
    m_epsilon.emplace_back();
    return int(m_edges.size() - 1);
}

Nfa::Fragment Nfa::embed(const Dfa& dfa) {
    // A state is live when an accepting state is reachable from it; dead ones are left out.
    const std::size_t n = dfa.state_count();
    std::vector<std::vector<Dfa::State>> preds(n);
    for (std::size_t s = 0; s < n; ++s) {
        for (std::size_t c = 0; c < dfa.letter_count(); ++c) {
            preds[dfa.next(Dfa::State(s), c)].push_back(Dfa::State(s));
        }
    }
    std::vector<bool> live(n, false);
    std::deque<Dfa::State> queue;
    for (std::size_t s = 0; s < n; ++s) {
        if (dfa.accepting(Dfa::State(s))) {
            live[s] = true;
            queue.push_back(Dfa::State(s));
        }
    }
    while (!queue.empty()) {
        const Dfa::State s = queue.front();
        queue.pop_front();
        for (Dfa::State p : preds[s]) {
            if (!live[p]) {
                live[p] = true;
                queue.push_back(p);
            }
        }
    }

    std::vector<int> state_of(n, -1);
    for (std::size_t s = 0; s < n; ++s) {
        if (live[s] || s == dfa.start()) {
            state_of[s] = add_state();
        }
    }
    const int accept = add_state();
    for (std::size_t s = 0; s < n; ++s) {
        if (state_of[s] < 0) {
            continue;
        }
        // One edge per live target, carrying every letter that leads there.
        std::map<Dfa::State, LetterSet> by_target;
        for (std::size_t c = 0; c < dfa.letter_count(); ++c) {
            const Dfa::State t = dfa.next(Dfa::State(s), c);
            if (live[t]) {
                auto [it, inserted] = by_target.try_emplace(t, LetterSet(m_letters));
                it->second.insert(c);
            }
        }
        for (auto& [t, letters] : by_target) {
            add_edge(state_of[s], state_of[t], std::move(letters));
        }
        if (dfa.accepting(Dfa::State(s))) {
            add_epsilon(state_of[s], accept);
        }
    }
    return {state_of[dfa.start()], accept};
}

void Nfa::close(std::vector<int>& states) const {
    std::vector<int> stack(states.begin(), states.end());
    std::vector<bool> in(m_edges.size(), false);
    for (int s : states) {
        in[std::size_t(s)] = true;
    }
    while (!stack.empty()) {
        const int s = stack.back();
        stack.pop_back();
        for (int t : m_epsilon[std::size_t(s)]) {
            if (!in[std::size_t(t)]) {
                in[std::size_t(t)] = true;
                states.push_back(t);
                stack.push_back(t);
            }
        }
    }
    std::sort(states.begin(), states.end());
}

Expected<Dfa> Nfa::determinise(Fragment fragment, std::size_t max_states) const {
    std::map<std::vector<int>, Dfa::State> ids;
    std::vector<std::vector<int>> sets;
    std::vector<Dfa::State> table;
    auto id_of = [&](std::vector<int> set) {
        auto [it, inserted] = ids.emplace(set, Dfa::State(sets.size()));
        if (inserted) {
            sets.push_back(std::move(set));
        }
        return it->second;
    };
    std::vector<int> start{fragment.start};
    close(start);
    id_of(std::move(start));

    std::vector<std::vector<int>> moves(m_letters);
    for (std::size_t i = 0; i < sets.size(); ++i) {
        if (sets.size() > max_states) {
            return Diagnostic{Severity::Error,
                              ErrorKind::TooManyStates,
                              "the expression needs more than " + std::to_string(max_states)
                                  + " automaton states",
                              {},
                              {}};
        }
        for (auto& move : moves) {
            move.clear();
        }
        for (int s : sets[i]) {
            for (const Edge& edge : m_edges[std::size_t(s)]) {
                edge.letters.for_each([&](std::size_t c) { moves[c].push_back(edge.target); });
            }
        }
        for (std::size_t c = 0; c < m_letters; ++c) {
            std::vector<int> target = moves[c];
            std::sort(target.begin(), target.end());
            target.erase(std::unique(target.begin(), target.end()), target.end());
            close(target);
            target.erase(std::unique(target.begin(), target.end()), target.end());
            table.push_back(id_of(std::move(target)));
        }
    }
    std::vector<bool> accept(sets.size());
    for (std::size_t i = 0; i < sets.size(); ++i) {
        accept[i] = std::binary_search(sets[i].begin(), sets[i].end(), fragment.accept);
    }
    return Dfa(m_letters, 0, std::move(table), std::move(accept));
}

}  // namespace lpe::detail
