// Automata for light path expressions: a minimised DFA over letter classes, compiled once per
// expression and bound to a log's vertex kinds as a flat table next[state * n_kinds + kind].
//
// Compilation works over a finite alphabet of representative vertices: the labels an
// expression mentions, crossed with every event and scattering type, split into classes of
// vertices no predicate of the expression can tell apart. Any concrete vertex falls in exactly
// one class, so the DFA over classes decides every vertex kind a log can hold.
#pragma once

#include "lpe/alphabet.h"
#include "lpe/diagnostic.h"
#include "lpe/expression.h"

#include <cstddef>
#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

namespace lpe {

/// The default limit on the states of any automaton built while compiling one expression.
constexpr std::size_t kDefaultMaxStates = 20000;

/// A complete deterministic automaton over letters 0..letter_count()-1. Immutable once built;
/// safe to share between threads.
class Dfa {
public:
    using State = std::uint32_t;

    Dfa() = default;
    Dfa(std::size_t letter_count, State start, std::vector<State> next, std::vector<bool> accept);

    std::size_t letter_count() const { return m_letters; }
    std::size_t state_count() const { return m_accept.size(); }
    State start() const { return m_start; }
    State next(State s, std::size_t letter) const { return m_next[s * m_letters + letter]; }
    bool accepting(State s) const { return m_accept[s]; }
    const std::vector<State>& table() const { return m_next; }

    /// Runs the automaton over a word of letters.
    bool accepts(const std::vector<std::size_t>& word) const;

    /// The equivalent DFA with the fewest states, renumbered in breadth-first order from the
    /// start (letters in order), so that equal languages give identical tables.
    Dfa minimised() const;
    /// Same letters, accepting exactly the words this one rejects.
    Dfa complemented() const;
    /// Whether any word is accepted.
    bool empty() const;

    friend bool operator==(const Dfa& a, const Dfa& b);

private:
    std::size_t m_letters = 0;
    State m_start = 0;
    std::vector<State> m_next;
    std::vector<bool> m_accept;
};

enum class BooleanOp { Union, Intersection, Difference, SymmetricDifference };

/// The product automaton of two DFAs over the same letters (not minimised). Fails with
/// TooManyStates past `max_states`.
Expected<Dfa> product(const Dfa& a, const Dfa& b, BooleanOp op, std::size_t max_states);

/// A finite alphabet of representative vertices, grouped into classes no predicate in `tests`
/// can tell apart. Letter i of a class DFA is class i; representative(i) is its simplest vertex.
class LetterClasses {
public:
    /// Classes of `vertices` under `predicates` (their order fixes the class order: the class of
    /// the first vertex is 0, and so on). `vertices` should be sorted simplest first.
    LetterClasses(const std::vector<Vertex>& vertices, std::vector<VertexPredicate> predicates);

    std::size_t size() const { return m_representatives.size(); }
    const Vertex& representative(std::size_t cls) const { return m_representatives[cls]; }
    /// The class of any vertex, representative or not; -1 when its combination of predicate
    /// results was never seen among the alphabet it was built from.
    int class_of(const Vertex& v) const;
    const std::vector<VertexPredicate>& predicates() const { return m_predicates; }

private:
    std::string signature_of(const Vertex& v) const;
    std::vector<VertexPredicate> m_predicates;
    std::vector<Vertex> m_representatives;
    std::unordered_map<std::string, int> m_class_of_signature;
};

/// Which vertices an alphabet may hold.
enum class VertexUniverse {
    /// Every event and scattering type, labels on every vertex: what any log could hold.
    Any,
    /// What the renderer produces: no V, no s; C and B unlabelled; L with a light label only.
    Renderer,
};

/// The labels a tree mentions, as written ('m1' gives "m1").
std::vector<std::string> mentioned_labels(const Node& node);

/// Every vertex of `universe` whose labels come from `labels` (or none), simplest first:
/// fewer labels, then event and scattering order.
std::vector<Vertex> enumerate_vertices(const std::vector<std::string>& labels,
                                       VertexUniverse universe);

/// Compiles a tree to a minimised DFA over `classes`. The result accepts exactly the vertex
/// sequences the tree matches; intersect with well_formed_paths() for whole paths.
Expected<Dfa> compile_tree(const Node& root,
                           const LetterClasses& classes,
                           std::size_t max_states = kDefaultMaxStates);

/// The DFA of well-formed paths (C, R/T/V vertices, one L/O/B) over `classes`.
Dfa well_formed_paths(const LetterClasses& classes);

/// A DFA bound to one set of vertex kinds: next(state, kind) is a table lookup. Immutable;
/// share it between threads and keep one cursor (a State) per thread.
class KindDfa {
public:
    using State = std::uint32_t;

    KindDfa() = default;
    KindDfa(std::size_t kind_count, State start, std::vector<State> next, std::vector<bool> accept);

    std::size_t kind_count() const { return m_kinds; }
    std::size_t state_count() const { return m_accept.size(); }
    State start() const { return m_start; }
    State next(State s, VertexKindTable::KindId kind) const { return m_next[s * m_kinds + kind]; }
    bool accepting(State s) const { return m_accept[s] != 0; }
    /// Runs over a signature (a sequence of kind ids).
    bool accepts(const std::vector<VertexKindTable::KindId>& signature) const;

private:
    std::size_t m_kinds = 0;
    State m_start = 0;
    std::vector<State> m_next;
    std::vector<std::uint8_t> m_accept;
};

/// An expression compiled once: its tree, its letter classes and its minimised DFA.
class CompiledExpression {
public:
    /// Parses and compiles. Errors are parse errors or TooManyStates; warnings come from the
    /// parser.
    static Expected<CompiledExpression> compile(std::string_view source,
                                                std::size_t max_states = kDefaultMaxStates);
    /// Compiles an already parsed expression.
    static Expected<CompiledExpression> compile(Expression expression,
                                                std::size_t max_states = kDefaultMaxStates);

    const Expression& expression() const { return m_expression; }
    const LetterClasses& classes() const { return m_classes; }
    /// The minimised DFA over classes(), whole expression (not yet intersected with the
    /// well-formed paths: every path a renderer records is well formed).
    const Dfa& dfa() const { return m_dfa; }

    /// Whether a path matches (the path should be well formed).
    bool matches(const Path& path) const;
    /// The DFA mapped onto a concrete alphabet of vertex kinds.
    KindDfa bind(const VertexKindTable& kinds) const;

private:
    CompiledExpression(Expression expression, LetterClasses classes, Dfa dfa);
    Expression m_expression;
    LetterClasses m_classes;
    Dfa m_dfa;
};

}  // namespace lpe
