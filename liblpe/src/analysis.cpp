// Static analysis over a shared alphabet: languages inside the well-formed paths, shortest
// witnesses, overlaps, gaps and equivalence.
#include "lpe/analysis.h"

#include "lpe/parser.h"

#include <algorithm>
#include <deque>
#include <set>
#include <tuple>

namespace lpe {

namespace {

// The distinct leaf predicates of the trees, plus one per event type so that the classes can
// tell the camera, the scattering vertices and the emitters apart.
std::vector<VertexPredicate> analysis_predicates(const std::vector<const Node*>& trees) {
    std::vector<VertexPredicate> predicates;
    for (int e = 0; e < kEventTypeCount; ++e) {
        VertexTest test;
        test.events = event_bit(EventType(e));
        predicates.push_back(VertexPredicate{{test}});
    }
    for (const Node* tree : trees) {
        std::vector<const VertexPredicate*> leaves;
        collect_predicates(*tree, leaves);
        for (const VertexPredicate* p : leaves) {
            if (std::find(predicates.begin(), predicates.end(), *p) == predicates.end()) {
                predicates.push_back(*p);
            }
        }
    }
    return predicates;
}

bool simpler(const Vertex& a, const Vertex& b) {
    return std::make_tuple(a.label_count(), a.event, a.scatter)
           < std::make_tuple(b.label_count(), b.event, b.scatter);
}

}  // namespace

Analyzer::Analyzer(LetterClasses classes, std::vector<Dfa> languages, std::size_t max_states)
    : m_classes(std::move(classes)), m_languages(std::move(languages)), m_max_states(max_states) {}

Expected<Analyzer> Analyzer::create(const std::vector<const Node*>& trees, std::size_t max_states) {
    std::set<std::string> labels;
    for (const Node* tree : trees) {
        for (std::string& label : mentioned_labels(*tree)) {
            labels.insert(std::move(label));
        }
    }
    return make(trees, enumerate_vertices({labels.begin(), labels.end()}, VertexUniverse::Renderer),
                max_states);
}

Expected<Analyzer> Analyzer::create(const std::vector<const Node*>& trees,
                                    const VertexKindTable& kinds,
                                    std::size_t max_states) {
    std::vector<Vertex> vertices = kinds.kinds();
    std::stable_sort(vertices.begin(), vertices.end(), simpler);
    return make(trees, vertices, max_states);
}

Expected<Analyzer> Analyzer::make(const std::vector<const Node*>& trees,
                                  const std::vector<Vertex>& vertices,
                                  std::size_t max_states) {
    LetterClasses classes(vertices, analysis_predicates(trees));
    const Dfa paths = well_formed_paths(classes);
    std::vector<Dfa> languages;
    for (const Node* tree : trees) {
        Expected<Dfa> dfa = compile_tree(*tree, classes, max_states);
        if (!dfa) {
            return dfa.errors();
        }
        Expected<Dfa> inside = product(*dfa, paths, BooleanOp::Intersection, max_states);
        if (!inside) {
            Diagnostic d = inside.errors().front();
            d.span = tree->span;
            return d;
        }
        languages.push_back(inside->minimised());
    }
    return Analyzer(std::move(classes), std::move(languages), max_states);
}

std::optional<Path> Analyzer::shortest_path(const Dfa& dfa) const {
    std::vector<Path> paths = shortest_paths(dfa, 1);
    if (paths.empty()) {
        return std::nullopt;
    }
    return std::move(paths.front());
}

std::vector<Path> Analyzer::shortest_paths(const Dfa& dfa, std::size_t count) const {
    // reach[k][s]: an accepting state is reachable from s in exactly k letters. Enumerating
    // words depth-first under that test visits only prefixes of accepted words, shortest
    // lengths first and the simplest letters (lowest classes) first within a length.
    constexpr std::size_t kMaxLength = 64;
    const std::size_t n = dfa.state_count();
    const std::size_t letters = dfa.letter_count();
    std::vector<std::vector<bool>> reach(1, std::vector<bool>(n));
    for (std::size_t s = 0; s < n; ++s) {
        reach[0][s] = dfa.accepting(Dfa::State(s));
    }
    std::vector<Path> out;
    if (dfa.empty()) {
        return out;
    }
    for (std::size_t length = 1; length <= kMaxLength && out.size() < count; ++length) {
        std::vector<bool> next(n, false);
        for (std::size_t s = 0; s < n; ++s) {
            for (std::size_t c = 0; c < letters && !next[s]; ++c) {
                next[s] = reach[length - 1][dfa.next(Dfa::State(s), c)];
            }
        }
        reach.push_back(std::move(next));
        if (!reach[length][dfa.start()]) {
            continue;
        }
        std::vector<std::size_t> word;
        // Depth-first over the letters, pruned to prefixes that can still be completed.
        auto walk = [&](auto&& self, Dfa::State s, std::size_t remaining) -> void {
            if (out.size() >= count) {
                return;
            }
            if (remaining == 0) {
                Path path;
                for (std::size_t c : word) {
                    path.push_back(m_classes.representative(c));
                }
                out.push_back(std::move(path));
                return;
            }
            for (std::size_t c = 0; c < letters; ++c) {
                const Dfa::State t = dfa.next(s, c);
                if (reach[remaining - 1][t]) {
                    word.push_back(c);
                    self(self, t, remaining - 1);
                    word.pop_back();
                }
            }
        };
        walk(walk, dfa.start(), length);
    }
    return out;
}

Expected<std::optional<Path>> Analyzer::overlap(std::size_t i, std::size_t j) const {
    Expected<Dfa> both =
        product(m_languages[i], m_languages[j], BooleanOp::Intersection, m_max_states);
    if (!both) {
        return both.errors();
    }
    return shortest_path(*both);
}

Expected<std::optional<Path>> Analyzer::not_included(std::size_t i, std::size_t j) const {
    Expected<Dfa> only =
        product(m_languages[i], m_languages[j], BooleanOp::Difference, m_max_states);
    if (!only) {
        return only.errors();
    }
    return shortest_path(*only);
}

bool Analyzer::equivalent(std::size_t i, std::size_t j) const {
    // Minimised DFAs in canonical numbering are equal exactly when their languages are.
    return m_languages[i] == m_languages[j];
}

namespace {

Expected<PartitionReport> partition_report(const std::vector<NamedExpression>& aovs,
                                           const Expected<Analyzer>& analyzer,
                                           std::size_t max_gaps,
                                           std::size_t max_states);

std::vector<const Node*> partition_trees(const std::vector<NamedExpression>& aovs,
                                         const Expression& universe) {
    std::vector<const Node*> trees;
    for (const NamedExpression& aov : aovs) {
        trees.push_back(&aov.expression.root);
    }
    trees.push_back(&universe.root);
    return trees;
}

}  // namespace

Expected<PartitionReport> check_partition(const std::vector<NamedExpression>& aovs,
                                          const Expression& universe,
                                          std::size_t max_gaps,
                                          std::size_t max_states) {
    return partition_report(aovs, Analyzer::create(partition_trees(aovs, universe), max_states),
                            max_gaps, max_states);
}

Expected<PartitionReport> check_partition(const std::vector<NamedExpression>& aovs,
                                          const Expression& universe,
                                          const VertexKindTable& kinds,
                                          std::size_t max_gaps,
                                          std::size_t max_states) {
    return partition_report(aovs,
                            Analyzer::create(partition_trees(aovs, universe), kinds, max_states),
                            max_gaps, max_states);
}

namespace {

Expected<PartitionReport> partition_report(const std::vector<NamedExpression>& aovs,
                                           const Expected<Analyzer>& analyzer,
                                           std::size_t max_gaps,
                                           std::size_t max_states) {
    if (!analyzer) {
        return analyzer.errors();
    }
    const std::size_t u = aovs.size();
    PartitionReport report;

    // Overlaps, pair by pair.
    for (std::size_t i = 0; i < aovs.size(); ++i) {
        if (analyzer->language(i).empty()) {
            report.empty_aovs.push_back(i);
        }
        for (std::size_t j = i + 1; j < aovs.size(); ++j) {
            Expected<std::optional<Path>> both = analyzer->overlap(i, j);
            if (!both) {
                return both.errors();
            }
            if (*both) {
                report.overlaps.push_back({i, j, **both});
            }
        }
        Expected<std::optional<Path>> outside = analyzer->not_included(i, u);
        if (!outside) {
            return outside.errors();
        }
        if (*outside) {
            report.outside.push_back({i, **outside});
        }
    }

    // Gaps: the universe minus the union of every AOV.
    Dfa uncovered = analyzer->language(u);
    for (std::size_t i = 0; i < aovs.size(); ++i) {
        Expected<Dfa> rest =
            product(uncovered, analyzer->language(i), BooleanOp::Difference, max_states);
        if (!rest) {
            return rest.errors();
        }
        uncovered = rest->minimised();
    }
    report.gaps = analyzer->shortest_paths(uncovered, max_gaps);
    return report;
}

}  // namespace

Expected<EquivalenceResult> compare_expressions(const Expression& first,
                                                const Expression& second,
                                                std::size_t max_states) {
    Expected<Analyzer> analyzer = Analyzer::create({&first.root, &second.root}, max_states);
    if (!analyzer) {
        return analyzer.errors();
    }
    EquivalenceResult result;
    result.equivalent = analyzer->equivalent(0, 1);
    if (!result.equivalent) {
        Expected<std::optional<Path>> a = analyzer->not_included(0, 1);
        Expected<std::optional<Path>> b = analyzer->not_included(1, 0);
        if (!a) {
            return a.errors();
        }
        if (!b) {
            return b.errors();
        }
        result.only_in_first = *a;
        result.only_in_second = *b;
    }
    return result;
}

}  // namespace lpe
