// Static analysis of expressions, without a render: emptiness, inclusion, equivalence, and
// whether a set of named expressions partitions a universe, each answer with the shortest path
// that proves it.
//
// Every question is asked inside the well-formed paths of an alphabet: by default the vertices
// the renderer can produce (no V, no s) carrying the labels the expressions mention; or the
// vertex kinds of a log.
#pragma once

#include "lpe/alphabet.h"
#include "lpe/automaton.h"
#include "lpe/diagnostic.h"
#include "lpe/expression.h"

#include <optional>
#include <string>
#include <vector>

namespace lpe {

/// A shared alphabet for comparing several expressions, with each one compiled over it and
/// intersected with the well-formed paths.
class Analyzer {
public:
    /// Builds the alphabet from the labels of `trees` over the renderer's vertices.
    static Expected<Analyzer> create(const std::vector<const Node*>& trees,
                                     std::size_t max_states = kDefaultMaxStates);
    /// Builds the alphabet from a log's vertex kinds.
    static Expected<Analyzer> create(const std::vector<const Node*>& trees,
                                     const VertexKindTable& kinds,
                                     std::size_t max_states = kDefaultMaxStates);

    /// The automaton of tree `i` (as given to create) restricted to well-formed paths.
    const Dfa& language(std::size_t i) const { return m_languages[i]; }
    std::size_t size() const { return m_languages.size(); }
    const LetterClasses& classes() const { return m_classes; }
    std::size_t max_states() const { return m_max_states; }

    /// The shortest accepted path (the simplest vertices first among equals), if any.
    std::optional<Path> shortest_path(const Dfa& dfa) const;
    /// Up to `count` accepted paths, shortest first.
    std::vector<Path> shortest_paths(const Dfa& dfa, std::size_t count) const;

    /// A path in both i and j, if they overlap.
    Expected<std::optional<Path>> overlap(std::size_t i, std::size_t j) const;
    /// A path in i and not in j, if i is not included in j.
    Expected<std::optional<Path>> not_included(std::size_t i, std::size_t j) const;
    /// Whether i and j match the same paths.
    bool equivalent(std::size_t i, std::size_t j) const;

private:
    Analyzer(LetterClasses classes, std::vector<Dfa> languages, std::size_t max_states);
    static Expected<Analyzer> make(const std::vector<const Node*>& trees,
                                   const std::vector<Vertex>& vertices,
                                   std::size_t max_states);
    LetterClasses m_classes;
    std::vector<Dfa> m_languages;
    std::size_t m_max_states;
};

/// An expression with the name of the AOV it defines.
struct NamedExpression {
    std::string name;
    Expression expression;
};

/// What check_partition found.
struct PartitionReport {
    struct Overlap {
        std::size_t first, second;  ///< indices into the AOVs
        Path witness;               ///< shortest path in both
    };
    struct Outside {
        std::size_t aov;  ///< index into the AOVs
        Path witness;     ///< shortest path of the AOV outside the universe
    };
    std::vector<Overlap> overlaps;
    std::vector<Path> gaps;  ///< shortest paths of the universe in no AOV (up to a few)
    std::vector<Outside> outside;
    std::vector<std::size_t> empty_aovs;  ///< AOVs that match no well-formed path

    bool disjoint() const { return overlaps.empty(); }
    bool covers() const { return gaps.empty(); }
    bool partitions() const { return overlaps.empty() && gaps.empty() && outside.empty(); }
};

/// Whether `aovs` are pairwise disjoint, cover `universe` and stay inside it. Reports every
/// overlapping pair, up to `max_gaps` uncovered paths and every AOV that leaves the universe,
/// each with its shortest witness.
Expected<PartitionReport> check_partition(const std::vector<NamedExpression>& aovs,
                                          const Expression& universe,
                                          std::size_t max_gaps = 3,
                                          std::size_t max_states = kDefaultMaxStates);
/// The same, over the vertex kinds of a log instead of everything the renderer could produce:
/// only what this render can contain counts.
Expected<PartitionReport> check_partition(const std::vector<NamedExpression>& aovs,
                                          const Expression& universe,
                                          const VertexKindTable& kinds,
                                          std::size_t max_gaps = 3,
                                          std::size_t max_states = kDefaultMaxStates);

/// Whether two expressions match the same well-formed paths; when not, a path one matches and
/// the other does not.
struct EquivalenceResult {
    bool equivalent = false;
    std::optional<Path> only_in_first;
    std::optional<Path> only_in_second;
};
Expected<EquivalenceResult> compare_expressions(const Expression& first,
                                                const Expression& second,
                                                std::size_t max_states = kDefaultMaxStates);

}  // namespace lpe
