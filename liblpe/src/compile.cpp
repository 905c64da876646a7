// Compiling expression trees to minimised DFAs over letter classes. Regular operators become
// Thompson fragments; boolean operators are exact on DFAs (product or complement) whose result
// is embedded back as a fragment, so booleans nest anywhere.
#include "letter_set.h"
#include "nfa.h"

#include "lpe/automaton.h"

#include <optional>

namespace lpe {

namespace {

using detail::LetterSet;
using detail::Nfa;

class TreeCompiler {
public:
    TreeCompiler(const LetterClasses& classes, std::size_t max_states)
        : m_classes(classes), m_max_states(max_states) {}

    // The minimised DFA of `node`, or the first error (with the span of the node at fault).
    Expected<Dfa> to_dfa(const Node& node) {
        Nfa nfa(m_classes.size());
        std::optional<Nfa::Fragment> fragment = build(nfa, node);
        if (m_error) {
            return *m_error;
        }
        Expected<Dfa> dfa = nfa.determinise(*fragment, m_max_states);
        if (!dfa) {
            return with_span(dfa.errors().front(), node);
        }
        return dfa->minimised();
    }

private:
    Diagnostic with_span(Diagnostic d, const Node& node) const {
        d.span = node.span;
        d.notes.push_back(
            "patterns such as .*X.{n} need 2^n states; raise the state limit only if this is "
            "intended");
        return d;
    }

    LetterSet letters_of(const VertexPredicate& predicate) const {
        LetterSet set(m_classes.size());
        for (std::size_t c = 0; c < m_classes.size(); ++c) {
            if (predicate.matches(m_classes.representative(c))) {
                set.insert(c);
            }
        }
        return set;
    }

    std::optional<Nfa::Fragment> fail(Diagnostic d) {
        if (!m_error) {
            m_error = std::move(d);
        }
        return std::nullopt;
    }

    std::optional<Nfa::Fragment> build(Nfa& nfa, const Node& node) {
        // Thompson automata of repeated repeats grow multiplicatively; stop them early.
        if (nfa.state_count() > 16 * m_max_states) {
            return fail(with_span({Severity::Error,
                                   ErrorKind::TooManyStates,
                                   "the expression needs more than "
                                       + std::to_string(16 * m_max_states) + " automaton states",
                                   {},
                                   {}},
                                  node));
        }
        switch (node.kind) {
            case NodeKind::Vertex: {
                const int start = nfa.add_state();
                const int accept = nfa.add_state();
                nfa.add_edge(start, accept, letters_of(node.predicate));
                return Nfa::Fragment{start, accept};
            }
            case NodeKind::Sequence: {
                std::optional<Nfa::Fragment> whole;
                for (const Node& child : node.children) {
                    std::optional<Nfa::Fragment> part = build(nfa, child);
                    if (!part) {
                        return std::nullopt;
                    }
                    if (whole) {
                        nfa.add_epsilon(whole->accept, part->start);
                        whole->accept = part->accept;
                    } else {
                        whole = part;
                    }
                }
                return whole;
            }
            case NodeKind::Union: {
                const int start = nfa.add_state();
                const int accept = nfa.add_state();
                for (const Node& child : node.children) {
                    std::optional<Nfa::Fragment> part = build(nfa, child);
                    if (!part) {
                        return std::nullopt;
                    }
                    nfa.add_epsilon(start, part->start);
                    nfa.add_epsilon(part->accept, accept);
                }
                return Nfa::Fragment{start, accept};
            }
            case NodeKind::Repeat:
                return build_repeat(nfa, node);
            case NodeKind::Intersection:
            case NodeKind::Difference:
            case NodeKind::Complement: {
                Expected<Dfa> dfa = boolean_dfa(node);
                if (!dfa) {
                    return fail(dfa.errors().front());
                }
                return nfa.embed(*dfa);
            }
        }
        return std::nullopt;
    }

    // child{min,max}: min copies, then max-min optional copies, or a star when unbounded.
    std::optional<Nfa::Fragment> build_repeat(Nfa& nfa, const Node& node) {
        const Node& child = node.children[0];
        const int start = nfa.add_state();
        int tail = start;
        for (int i = 0; i < node.min; ++i) {
            std::optional<Nfa::Fragment> part = build(nfa, child);
            if (!part) {
                return std::nullopt;
            }
            nfa.add_epsilon(tail, part->start);
            tail = part->accept;
        }
        const int accept = nfa.add_state();
        nfa.add_epsilon(tail, accept);
        if (node.max < 0) {
            std::optional<Nfa::Fragment> part = build(nfa, child);
            if (!part) {
                return std::nullopt;
            }
            nfa.add_epsilon(tail, part->start);
            nfa.add_epsilon(part->accept, part->start);
            nfa.add_epsilon(part->accept, accept);
            return Nfa::Fragment{start, accept};
        }
        for (int i = node.min; i < node.max; ++i) {
            std::optional<Nfa::Fragment> part = build(nfa, child);
            if (!part) {
                return std::nullopt;
            }
            nfa.add_epsilon(tail, part->start);
            nfa.add_epsilon(part->accept, accept);
            tail = part->accept;
        }
        return Nfa::Fragment{start, accept};
    }

    // Booleans are exact: complete DFAs of the operands, combined state by state.
    Expected<Dfa> boolean_dfa(const Node& node) {
        Expected<Dfa> first = to_dfa(node.children[0]);
        if (!first) {
            return first;
        }
        if (node.kind == NodeKind::Complement) {
            return first->complemented().minimised();
        }
        Dfa result = std::move(first).value();
        const BooleanOp op =
            node.kind == NodeKind::Intersection ? BooleanOp::Intersection : BooleanOp::Difference;
        for (std::size_t i = 1; i < node.children.size(); ++i) {
            Expected<Dfa> next = to_dfa(node.children[i]);
            if (!next) {
                return next;
            }
            Expected<Dfa> combined = product(result, *next, op, m_max_states);
            if (!combined) {
                return with_span(combined.errors().front(), node);
            }
            result = combined->minimised();
        }
        return result;
    }

    const LetterClasses& m_classes;
    std::size_t m_max_states;
    std::optional<Diagnostic> m_error;
};

}  // namespace

Expected<Dfa> compile_tree(const Node& root, const LetterClasses& classes, std::size_t max_states) {
    return TreeCompiler(classes, max_states).to_dfa(root);
}

}  // namespace lpe
