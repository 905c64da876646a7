// Deterministic automata: minimisation with canonical numbering, complement, emptiness, products.
#include "lpe/automaton.h"

#include <deque>
#include <map>

namespace lpe {

Dfa::Dfa(std::size_t letter_count, State start, std::vector<State> next, std::vector<bool> accept)
    : m_letters(letter_count),
      m_start(start),
      m_next(std::move(next)),
      m_accept(std::move(accept)) {
    LPE_CHECK_EQ(m_next.size(), m_accept.size() * m_letters);
}

bool Dfa::accepts(const std::vector<std::size_t>& word) const {
    State s = m_start;
    for (std::size_t letter : word) {
        s = next(s, letter);
    }
    return accepting(s);
}

Dfa Dfa::minimised() const {
    const std::size_t n = state_count();
    // Moore's partition refinement: split classes by (class, successor classes) until stable.
    std::vector<State> cls(n);
    for (std::size_t s = 0; s < n; ++s) {
        cls[s] = m_accept[s] ? 1 : 0;
    }
    std::size_t class_count = 0;
    for (;;) {
        std::map<std::vector<State>, State> ids;
        std::vector<State> refined(n);
        std::vector<State> key(m_letters + 1);
        for (std::size_t s = 0; s < n; ++s) {
            key[0] = cls[s];
            for (std::size_t c = 0; c < m_letters; ++c) {
                key[c + 1] = cls[next(State(s), c)];
            }
            auto [it, inserted] = ids.emplace(key, State(ids.size()));
            refined[s] = it->second;
        }
        cls = std::move(refined);
        if (ids.size() == class_count) {
            break;
        }
        class_count = ids.size();
    }

    // Number the classes breadth-first from the start, letters in order: a canonical form.
    std::vector<State> number(class_count, State(-1));
    std::vector<State> representative;
    std::deque<State> queue;
    number[cls[m_start]] = 0;
    representative.push_back(m_start);
    queue.push_back(m_start);
    while (!queue.empty()) {
        const State s = queue.front();
        queue.pop_front();
        for (std::size_t c = 0; c < m_letters; ++c) {
            const State t = next(s, c);
            if (number[cls[t]] == State(-1)) {
                number[cls[t]] = State(representative.size());
                representative.push_back(t);
                queue.push_back(t);
            }
        }
    }
    const std::size_t m = representative.size();
    std::vector<State> table(m * m_letters);
    std::vector<bool> accept(m);
    for (std::size_t i = 0; i < m; ++i) {
        const State s = representative[i];
        accept[i] = m_accept[s];
        for (std::size_t c = 0; c < m_letters; ++c) {
            table[i * m_letters + c] = number[cls[next(s, c)]];
        }
    }
    return Dfa(m_letters, 0, std::move(table), std::move(accept));
}

Dfa Dfa::complemented() const {
    std::vector<bool> accept(m_accept.size());
    for (std::size_t s = 0; s < accept.size(); ++s) {
        accept[s] = !m_accept[s];
    }
    return Dfa(m_letters, m_start, m_next, std::move(accept));
}

bool Dfa::empty() const {
    std::vector<bool> seen(state_count(), false);
    std::deque<State> queue{m_start};
    seen[m_start] = true;
    while (!queue.empty()) {
        const State s = queue.front();
        queue.pop_front();
        if (m_accept[s]) {
            return false;
        }
        for (std::size_t c = 0; c < m_letters; ++c) {
            const State t = next(s, c);
            if (!seen[t]) {
                seen[t] = true;
                queue.push_back(t);
            }
        }
    }
    return true;
}

bool operator==(const Dfa& a, const Dfa& b) {
    return a.m_letters == b.m_letters && a.m_start == b.m_start && a.m_next == b.m_next
           && a.m_accept == b.m_accept;
}

Expected<Dfa> product(const Dfa& a, const Dfa& b, BooleanOp op, std::size_t max_states) {
    LPE_CHECK_EQ(a.letter_count(), b.letter_count());
    const std::size_t letters = a.letter_count();
    // Only the pairs reachable from the start pair are built.
    std::map<std::pair<Dfa::State, Dfa::State>, Dfa::State> ids;
    std::vector<std::pair<Dfa::State, Dfa::State>> pairs;
    std::vector<Dfa::State> table;
    auto id_of = [&](Dfa::State x, Dfa::State y) {
        auto [it, inserted] = ids.emplace(std::make_pair(x, y), Dfa::State(pairs.size()));
        if (inserted) {
            pairs.emplace_back(x, y);
        }
        return it->second;
    };
    id_of(a.start(), b.start());
    for (std::size_t i = 0; i < pairs.size(); ++i) {
        if (pairs.size() > max_states) {
            return Diagnostic{Severity::Error,
                              ErrorKind::TooManyStates,
                              "combining the operands needs more than " + std::to_string(max_states)
                                  + " automaton states",
                              {},
                              {}};
        }
        const auto [x, y] = pairs[i];
        for (std::size_t c = 0; c < letters; ++c) {
            table.push_back(id_of(a.next(x, c), b.next(y, c)));
        }
    }
    std::vector<bool> accept(pairs.size());
    for (std::size_t i = 0; i < pairs.size(); ++i) {
        const bool in_a = a.accepting(pairs[i].first);
        const bool in_b = b.accepting(pairs[i].second);
        switch (op) {
            case BooleanOp::Union:
                accept[i] = in_a || in_b;
                break;
            case BooleanOp::Intersection:
                accept[i] = in_a && in_b;
                break;
            case BooleanOp::Difference:
                accept[i] = in_a && !in_b;
                break;
            case BooleanOp::SymmetricDifference:
                accept[i] = in_a != in_b;
                break;
        }
    }
    return Dfa(letters, 0, std::move(table), std::move(accept));
}

}  // namespace lpe
