// The parsed form of a light path expression: a tree of sequence, repetition and boolean nodes
// whose leaves are single-vertex predicates.
#pragma once

#include "lpe/alphabet.h"
#include "lpe/diagnostic.h"

#include <cstdint>
#include <string>
#include <vector>

namespace lpe {

/// A test on a vertex's label strings.
struct LabelTest {
    enum class Mode : std::uint8_t {
        AnyOf,   ///< carries at least one of `labels` ('a' or ['a''b'])
        NoneOf,  ///< carries none of `labels`, unlabelled vertices included ([^'a''b'])
    };
    Mode mode = Mode::AnyOf;
    std::vector<std::string> labels;

    bool matches(const Vertex& v) const;
    friend bool operator==(const LabelTest& a, const LabelTest& b) {
        return a.mode == b.mode && a.labels == b.labels;
    }
};

/// Bit masks over EventType and Scatter values (bit i is the enumerator with value i).
constexpr std::uint8_t kAllEvents = (1u << kEventTypeCount) - 1;
constexpr std::uint8_t kAllScatters = (1u << kScatterCount) - 1;
constexpr std::uint8_t event_bit(EventType e) {
    return std::uint8_t(1u << unsigned(e));
}
constexpr std::uint8_t scatter_bit(Scatter s) {
    return std::uint8_t(1u << unsigned(s));
}

/// One tuple <events scatters labels...>: every part must hold.
struct VertexTest {
    std::uint8_t events = kAllEvents;
    std::uint8_t scatters = kAllScatters;
    std::vector<LabelTest> labels;

    bool matches(const Vertex& v) const;
    /// False when no vertex can pass the event and scattering parts (<VD>, <CG>).
    bool satisfiable() const;
    friend bool operator==(const VertexTest& a, const VertexTest& b) {
        return a.events == b.events && a.scatters == b.scatters && a.labels == b.labels;
    }
};

/// A single-vertex item: a vertex passes when it passes any of the tests (a set [<L.>O] has
/// two; everything else has one).
struct VertexPredicate {
    std::vector<VertexTest> any_of;

    bool matches(const Vertex& v) const;
    friend bool operator==(const VertexPredicate& a, const VertexPredicate& b) {
        return a.any_of == b.any_of;
    }
};

enum class NodeKind : std::uint8_t {
    Vertex,        ///< one vertex passing `predicate`
    Sequence,      ///< children in order (concatenation)
    Union,         ///< a | b | ... (alternation and boolean union are the same operation)
    Intersection,  ///< a & b & ...
    Difference,    ///< a - b - ... (left to right)
    Complement,    ///< ^a: every vertex sequence not matched by the child
    Repeat,        ///< child{min,max}; max < 0 means unbounded
};

/// One node of the expression tree. `span` covers the source text the node came from.
struct Node {
    NodeKind kind = NodeKind::Vertex;
    SourceSpan span;
    VertexPredicate predicate;   ///< NodeKind::Vertex only
    std::vector<Node> children;  ///< all other kinds
    int min = 1;                 ///< NodeKind::Repeat only
    int max = 1;                 ///< NodeKind::Repeat only; -1 is unbounded
};

/// A parsed expression, with its source text kept for diagnostics.
struct Expression {
    std::string source;
    Node root;
};

/// The expression fully bracketed, every implicit rule made explicit: `CRL` gives "C <R.> L",
/// `C.'1'.*` gives "C <..'1'> .*". The result parses back to the same tree.
std::string to_explicit_string(const Node& node);
std::string to_explicit_string(const VertexPredicate& predicate);

/// The canonical form of a union of tests, as the parser builds sets: tests that only name
/// events merge into one, then those that only name scattering types, then those that only
/// require one of some labels; every other test follows in order. Same vertices, one spelling.
VertexPredicate canonical_union(const std::vector<VertexTest>& members);

/// Every leaf predicate of the tree, in source order.
void collect_predicates(const Node& node, std::vector<const VertexPredicate*>& out);

}  // namespace lpe
