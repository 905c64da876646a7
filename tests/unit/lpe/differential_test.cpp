// Randomized differential tests: an independent backtracking matcher over the parsed tree checks
// compiled and bound automata, boolean laws, static analysis and the explicit notation.
#include "lpe/alphabet.h"
#include "lpe/analysis.h"
#include "lpe/automaton.h"
#include "lpe/expression.h"
#include "lpe/parser.h"
#include "lpe/path_notation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <optional>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace {

using lpe::EventType;
using lpe::Lobe;
using lpe::Node;
using lpe::NodeKind;
using lpe::Path;
using lpe::Scatter;
using lpe::Vertex;

// ---------------------------------------------------------------------------------------------
// An independent vertex matcher, written from the field documentation in expression.h and
// alphabet.h, not from the library's code.

// The label strings a vertex carries: its object label, "m" + its material label, "m" + its
// lobe name.
std::vector<std::string> label_strings(const Vertex& v) {
    std::vector<std::string> out;
    if (!v.object_label.empty()) {
        out.push_back(v.object_label);
    }
    if (!v.material_label.empty()) {
        out.push_back("m" + v.material_label);
    }
    if (v.lobe == Lobe::Coat) {
        out.push_back("mcoat");
    } else if (v.lobe == Lobe::Sheen) {
        out.push_back("msheen");
    }
    return out;
}

bool reference_label_test(const lpe::LabelTest& test, const Vertex& v) {
    const std::vector<std::string> carried = label_strings(v);
    bool carries_one = false;
    for (const std::string& wanted : test.labels) {
        carries_one = carries_one || std::count(carried.begin(), carried.end(), wanted) > 0;
    }
    return test.mode == lpe::LabelTest::Mode::AnyOf ? carries_one : !carries_one;
}

bool reference_vertex_test(const lpe::VertexTest& test, const Vertex& v) {
    const bool event_ok = ((test.events >> static_cast<unsigned>(v.event)) & 1u) != 0;
    const bool scatter_ok = ((test.scatters >> static_cast<unsigned>(v.scatter)) & 1u) != 0;
    if (!event_ok || !scatter_ok) {
        return false;
    }
    for (const lpe::LabelTest& label : test.labels) {
        if (!reference_label_test(label, v)) {
            return false;
        }
    }
    return true;
}

bool reference_predicate(const lpe::VertexPredicate& predicate, const Vertex& v) {
    for (const lpe::VertexTest& test : predicate.any_of) {
        if (reference_vertex_test(test, v)) {
            return true;
        }
    }
    return false;
}

// ---------------------------------------------------------------------------------------------
// The reference matcher: for a node and a start position, the set of end positions (a bit mask;
// paths stay far below 32 vertices) of the sub-paths path[start, end) the node matches.

using Ends = std::uint32_t;

class ReferenceMatcher {
public:
    explicit ReferenceMatcher(const Path& path) : m_path(path) {}

    bool matches(const Node& root) { return ((ends(root, 0) >> m_path.size()) & 1u) != 0; }

    Ends ends(const Node& node, std::size_t start) {
        const auto key = std::make_pair(&node, start);
        if (auto it = m_memo.find(key); it != m_memo.end()) {
            return it->second;
        }
        const Ends result = compute(node, start);
        m_memo.emplace(key, result);
        return result;
    }

private:
    // Every end position from `start` to the end of the path.
    Ends all_from(std::size_t start) const {
        const Ends up_to_size = (Ends(1) << (m_path.size() + 1)) - 1;
        return up_to_size & ~((Ends(1) << start) - 1);
    }

    // The end positions reachable by matching `node` from any start in `starts`.
    Ends step(const Node& node, Ends starts) {
        Ends out = 0;
        for (std::size_t p = 0; p <= m_path.size(); ++p) {
            if ((starts >> p) & 1u) {
                out |= ends(node, p);
            }
        }
        return out;
    }

    Ends compute(const Node& node, std::size_t start) {
        switch (node.kind) {
            case NodeKind::Vertex:
                if (start < m_path.size() && reference_predicate(node.predicate, m_path[start])) {
                    return Ends(1) << (start + 1);
                }
                return 0;
            case NodeKind::Sequence: {
                Ends current = Ends(1) << start;
                for (const Node& child : node.children) {
                    current = step(child, current);
                }
                return current;
            }
            case NodeKind::Union: {
                Ends out = 0;
                for (const Node& child : node.children) {
                    out |= ends(child, start);
                }
                return out;
            }
            case NodeKind::Intersection: {
                Ends out = all_from(start);
                for (const Node& child : node.children) {
                    out &= ends(child, start);
                }
                return out;
            }
            case NodeKind::Difference: {
                Ends out = ends(node.children[0], start);
                for (std::size_t i = 1; i < node.children.size(); ++i) {
                    out &= ~ends(node.children[i], start);
                }
                return out;
            }
            case NodeKind::Complement:
                return all_from(start) & ~ends(node.children[0], start);
            case NodeKind::Repeat: {
                const Node& child = node.children[0];
                Ends current = Ends(1) << start;
                for (int i = 0; i < node.min; ++i) {
                    current = step(child, current);
                }
                if (node.max >= 0) {
                    Ends out = current;
                    for (int i = node.min; i < node.max; ++i) {
                        current = step(child, current);
                        out |= current;
                    }
                    return out;
                }
                // Unbounded: the closure, new positions only, so empty matches cannot loop.
                Ends out = current;
                Ends frontier = current;
                while (frontier != 0) {
                    const Ends reached = step(child, frontier);
                    frontier = reached & ~out;
                    out |= reached;
                }
                return out;
            }
        }
        ADD_FAILURE() << "unknown node kind";
        return 0;
    }

    const Path& m_path;
    std::map<std::pair<const Node*, std::size_t>, Ends> m_memo;
};

bool reference_matches(const Node& root, const Path& path) {
    return ReferenceMatcher(path).matches(root);
}

// ---------------------------------------------------------------------------------------------
// Randomness from std::mt19937 alone (its output is fixed by the standard; the distributions of
// <random> are not), so that a seed gives the same cases with every standard library.

class Random {
public:
    explicit Random(std::uint32_t seed) : m_engine(seed) {}

    // Uniform in [lo, hi] (the modulo bias is irrelevant here).
    int uniform(int lo, int hi) { return lo + int(m_engine() % std::uint32_t(hi - lo + 1)); }
    bool chance(double p) { return double(m_engine()) < p * 4294967296.0; }
    template <typename T>
    const T& pick(const std::vector<T>& items) {
        return items[std::size_t(uniform(0, int(items.size()) - 1))];
    }
    // Fisher-Yates.
    template <typename Container>
    void shuffle(Container& items) {
        for (std::size_t i = items.size(); i > 1; --i) {
            std::swap(items[i - 1], items[std::size_t(uniform(0, int(i) - 1))]);
        }
    }

private:
    std::mt19937 m_engine;
};

// ---------------------------------------------------------------------------------------------
// Random expressions, as source text in the grammar of parser.h.

class ExpressionGenerator {
public:
    explicit ExpressionGenerator(Random& random) : m_random(random) { new_labels(); }

    // Picks the labels the next expressions may mention: a few of the pool, so that letter
    // classes (and so the automata) stay small.
    void new_labels() {
        static const std::vector<std::string> kPool = {"'a'",  "'b'",     "'1'",     "'ma'",
                                                       "'m1'", "'mcoat'", "'msheen'"};
        m_labels = kPool;
        m_random.shuffle(m_labels);
        m_labels.resize(std::size_t(uniform(1, 3)));
    }

    // A whole expression of nesting depth at most `depth` + 1.
    std::string expression(int depth) {
        // Some shaped like a path (camera, anything, emitter), so that more paths match.
        if (chance(0.4)) {
            static const std::vector<std::string> kEmitters = {
                "L", "O", "B", "[LO]", "[OB]", "<L'a'>", "L'b'", ".", "[^RT]", "<[LOB]>"};
            return "C" + space() + "(" + set_expr(depth - 1) + ")" + space() + pick(kEmitters);
        }
        return set_expr(depth);
    }

    std::string set_expr(int depth) {
        if (depth <= 0 || !chance(0.3)) {
            return sequence(depth);
        }
        static const std::vector<std::string> kOps = {"|", "&", "-"};
        const std::string op = pick(kOps);
        const int operands = chance(0.8) ? 2 : 3;
        std::string out;
        for (int i = 0; i < operands; ++i) {
            if (i > 0) {
                out += space() + op + space();
            }
            // A bare sequence binds tighter than every boolean; anything else gets brackets.
            out += chance(0.3) ? sequence(depth - 1) : "(" + set_expr(depth - 1) + ")";
        }
        return out;
    }

private:
    bool chance(double p) { return m_random.chance(p); }
    int uniform(int lo, int hi) { return m_random.uniform(lo, hi); }
    template <typename T>
    const T& pick(const std::vector<T>& items) {
        return m_random.pick(items);
    }
    std::string space() { return chance(0.1) ? " " : ""; }

    // `count` distinct characters of `letters`, in a random order.
    std::string distinct(std::string letters, int count) {
        m_random.shuffle(letters);
        return letters.substr(0, std::size_t(count));
    }

    std::string label() { return pick(m_labels); }

    // `count` distinct labels of the palette (fewer if it is smaller).
    std::vector<std::string> distinct_labels(int count) {
        std::vector<std::string> labels = m_labels;
        m_random.shuffle(labels);
        labels.resize(std::min(labels.size(), std::size_t(count)));
        return labels;
    }

    std::string label_set(bool negated) {
        std::string out = negated ? "[^" : "[";
        for (const std::string& l : distinct_labels(uniform(1, 2))) {
            out += l;
        }
        return out + "]";
    }

    // 'a', ['a''b'] or [^'a''b'].
    std::string label_item() {
        const int which = uniform(0, 9);
        if (which < 6) {
            return label();
        }
        return label_set(which >= 8);
    }

    std::string event_set() {
        return (chance(0.4) ? "[^" : "[") + distinct("CRTVLOB", uniform(1, 3)) + "]";
    }
    std::string scatter_set() {
        return (chance(0.4) ? "[^" : "[") + distinct("DGSs", uniform(1, 2)) + "]";
    }

    // <event scatter labels...>, every slot optional but not all of them.
    std::string tuple() {
        std::string event;
        std::string scatter;
        switch (uniform(0, 4)) {
            case 0:
                break;
            case 1:
                event = ".";
                break;
            case 2:
                event = event_set();
                break;
            default:
                event = distinct("CRTVLOB", 1);
                break;
        }
        // A scattering slot needs the event slot before it.
        if (!event.empty()) {
            switch (uniform(0, 4)) {
                case 0:
                    break;
                case 1:
                    scatter = ".";
                    break;
                case 2:
                    scatter = scatter_set();
                    break;
                default:
                    scatter = distinct("DGSs", 1);
                    break;
            }
        }
        std::string labels;
        const int label_slots = uniform(0, 2);
        for (int i = 0; i < label_slots; ++i) {
            labels += chance(0.15) ? "." : label_item();
        }
        if (event.empty() && labels.empty()) {
            event = ".";
        }
        return "<" + event + scatter + labels + ">";
    }

    // A set outside a tuple: positive ones mix kinds and tuples, negated ones list one kind.
    std::string set() {
        if (chance(0.35)) {
            switch (uniform(0, 2)) {
                case 0:
                    return "[^" + distinct("CRTVLOB", uniform(1, 3)) + "]";
                case 1:
                    return "[^" + distinct("DGSs", uniform(1, 2)) + "]";
                default:
                    return label_set(true);
            }
        }
        std::vector<std::string> members;
        for (char c : distinct("CRTVLOB", uniform(0, 2))) {
            members.emplace_back(1, c);
        }
        for (char c : distinct("DGSs", uniform(0, 1))) {
            members.emplace_back(1, c);
        }
        for (const std::string& l : distinct_labels(uniform(0, 1))) {
            members.push_back(l);
        }
        const int tuples = members.empty() ? uniform(1, 2) : uniform(0, 1);
        for (int i = 0; i < tuples; ++i) {
            members.push_back(tuple());
        }
        m_random.shuffle(members);
        std::string out = "[";
        for (const std::string& m : members) {
            out += m;
        }
        return out + "]";
    }

    // One single-vertex item, with its postfix labels.
    std::string vertex_item() {
        std::string out;
        const int which = uniform(0, 19);
        if (which < 5) {
            out = distinct("CRTVLOB", 1);
        } else if (which < 7) {
            out = distinct("DGSs", 1);
        } else if (which < 10) {
            out = ".";
        } else if (which < 14) {
            out = tuple();
        } else if (which < 17) {
            out = set();
        } else {
            out = label_item();
        }
        const int postfix = chance(0.2) ? uniform(1, 2) : 0;
        for (int i = 0; i < postfix; ++i) {
            out += space() + label_item();
        }
        return out;
    }

    std::string quantifier() {
        switch (uniform(0, 15)) {
            case 0:
            case 1:
                return "?";
            case 2:
            case 3:
                return "*";
            case 4:
            case 5:
                return "+";
            case 6:
                return "{" + std::to_string(uniform(0, 3)) + "}";
            case 7: {
                const int lo = uniform(0, 2);
                return "{" + std::to_string(lo) + "," + space() + std::to_string(uniform(lo, 3))
                       + "}";
            }
            case 8:
                return "{" + std::to_string(uniform(0, 2)) + ",}";
            default:
                return "";
        }
    }

    std::string item(int depth) {
        if (depth > 0 && chance(0.2)) {
            return "(" + space() + set_expr(depth - 1) + space() + ")";
        }
        return vertex_item();
    }

    std::string unary(int depth) {
        if (chance(0.1)) {
            return "^" + space() + unary(depth);
        }
        return item(depth) + quantifier();
    }

    std::string sequence(int depth) {
        static const std::vector<int> kLengths = {1, 1, 1, 1, 2, 2, 2, 3, 3, 4};
        const int items = pick(kLengths);
        std::string out;
        for (int i = 0; i < items; ++i) {
            out += (i > 0 ? space() : "") + unary(depth);
        }
        return out;
    }

    Random& m_random;
    std::vector<std::string> m_labels;
};

// ---------------------------------------------------------------------------------------------
// Random paths, built directly as lpe::Path values.

class PathGenerator {
public:
    explicit PathGenerator(Random& random) : m_random(random) {}

    // Any vertex of the given event, with random scattering (R and T only) and labels. With
    // `renderer`, only what the renderer records: no V, no s, C and B unlabelled, a light label
    // only on L, lobes on glossy and singular reflections.
    Vertex vertex(EventType event, bool renderer = false) {
        static const std::vector<std::string> kObjects = {"", "", "a", "b", "1", "ma"};
        static const std::vector<std::string> kMaterials = {"", "", "a", "1"};
        Vertex v;
        v.event = event;
        if (lpe::has_scatter(event)) {
            static const std::vector<Scatter> kAll = {Scatter::Diffuse, Scatter::Glossy,
                                                      Scatter::Singular, Scatter::Straight};
            v.scatter =
                renderer ? kAll[std::size_t(uniform(0, 2))] : kAll[std::size_t(uniform(0, 3))];
        }
        const bool unlabelled =
            renderer && (event == EventType::Camera || event == EventType::Background);
        if (!unlabelled && chance(event == EventType::Camera ? 0.2 : 0.6)) {
            v.object_label = pick(kObjects);
        }
        if (!unlabelled && !(renderer && event == EventType::Light) && chance(0.5)) {
            v.material_label = pick(kMaterials);
        }
        const bool lobe_ok =
            !renderer || (event == EventType::Reflection && v.scatter != Scatter::Diffuse);
        if (lobe_ok && chance(0.3)) {
            v.lobe = chance(0.5) ? Lobe::Coat : Lobe::Sheen;
        }
        if (event == EventType::Light) {
            v.delta_light = chance(0.5);
        }
        return v;
    }

    Vertex any_vertex() { return vertex(EventType(uniform(0, lpe::kEventTypeCount - 1))); }

    // C, then R/T/V vertices, then one L/O/B.
    Path well_formed(bool renderer = false) {
        Path path;
        path.push_back(vertex(EventType::Camera, renderer));
        const int middle = uniform(0, 5);
        for (int i = 0; i < middle; ++i) {
            const int which = uniform(0, 19);
            const EventType event = which < 9    ? EventType::Reflection
                                    : which < 17 ? EventType::Transmission
                                                 : EventType::Volume;
            path.push_back(vertex(
                renderer && event == EventType::Volume ? EventType::Reflection : event, renderer));
        }
        static const std::vector<EventType> kEmitters = {EventType::Light, EventType::Object,
                                                         EventType::Background};
        path.push_back(vertex(pick(kEmitters), renderer));
        return path;
    }

    // `path` with one vertex redrawn (same event, other scattering and labels).
    Path near_miss(Path path) {
        if (!path.empty()) {
            const std::size_t i = std::size_t(uniform(0, int(path.size()) - 1));
            path[i] = vertex(path[i].event);
        }
        return path;
    }

    // Any vertices in any order, the empty sequence included.
    Path arbitrary() {
        Path path;
        const int length = uniform(0, 6);
        for (int i = 0; i < length; ++i) {
            path.push_back(any_vertex());
        }
        return path;
    }

private:
    bool chance(double p) { return m_random.chance(p); }
    int uniform(int lo, int hi) { return m_random.uniform(lo, hi); }
    template <typename T>
    const T& pick(const std::vector<T>& items) {
        return m_random.pick(items);
    }

    Random& m_random;
};

// ---------------------------------------------------------------------------------------------
// Helpers.

// The generator's depth: groups and booleans nest at most 4 levels deep (3, 2, 1, 0).
constexpr int kDepth = 3;
constexpr int kMaxReported = 8;

// The number of rounds of a test: `base` times LPE_DIFFERENTIAL_SCALE (default 1), so that a
// longer run (same seeds, more cases) is one environment variable away.
int scaled(int base) {
    const char* scale = std::getenv("LPE_DIFFERENTIAL_SCALE");
    const int factor = scale != nullptr ? std::max(1, std::atoi(scale)) : 1;
    return base * factor;
}

std::string describe(const Path& path) {
    return path.empty() ? std::string("(empty)") : "'" + lpe::format_path(path) + "'";
}

// Parses a generated expression; nullopt, with the source and the error reported, if it fails.
std::optional<lpe::Expression> parse_generated(const std::string& source) {
    lpe::Expected<lpe::Expression> parsed = lpe::parse_expression(source);
    if (!parsed) {
        ADD_FAILURE() << "generated expression does not parse: " << source << "\n  "
                      << parsed.errors().front().message;
        return std::nullopt;
    }
    return std::move(parsed).value();
}

bool is_too_many_states(const std::vector<lpe::Diagnostic>& errors) {
    return !errors.empty() && errors.front().kind == lpe::ErrorKind::TooManyStates;
}

// Counts compilations that hit the state limit; fails when they are not rare.
struct SkipCounter {
    int attempts = 0;
    int skipped = 0;
    void check() const {
        EXPECT_LT(skipped * 20, attempts) << skipped << " of " << attempts << " skipped";
    }
};

// The compiled expression; nullopt (counted as a skip) on TooManyStates, a test failure on
// any other error.
std::optional<lpe::CompiledExpression> compiled_or_skip(
    lpe::Expected<lpe::CompiledExpression> compiled,
    const std::string& source,
    SkipCounter& skips) {
    ++skips.attempts;
    if (compiled) {
        return std::move(compiled).value();
    }
    if (is_too_many_states(compiled.errors())) {
        ++skips.skipped;
    } else {
        ADD_FAILURE() << "compile failed: " << source << "\n  "
                      << compiled.errors().front().message;
    }
    return std::nullopt;
}

std::optional<lpe::CompiledExpression> compile_or_skip(const std::string& source,
                                                       SkipCounter& skips) {
    return compiled_or_skip(lpe::CompiledExpression::compile(source), source, skips);
}

std::optional<lpe::CompiledExpression> compile_or_skip(lpe::Expression expression,
                                                       SkipCounter& skips) {
    const std::string source = expression.source;
    return compiled_or_skip(lpe::CompiledExpression::compile(std::move(expression)), source, skips);
}

// One line per test: how many cases ran and how many were skipped.
void summary(const char* what, int cases, const SkipCounter& skips, const std::string& extra = "") {
    std::printf("[ summary  ] %s: %d cases, %d of %d compilations skipped (TooManyStates)%s\n",
                what, cases, skips.skipped, skips.attempts, extra.c_str());
}

// Records mismatches; reports the first few in full.
struct Mismatches {
    int count = 0;
    void add(const std::string& message) {
        if (++count <= kMaxReported) {
            ADD_FAILURE() << message;
        }
    }
};

void collect_nodes(const Node& node, std::vector<const Node*>& out) {
    out.push_back(&node);
    for (const Node& child : node.children) {
        collect_nodes(child, out);
    }
}

// The tree with nested sequences spliced into their parent (concatenation is associative).
Node flattened(const Node& node) {
    Node out = node;
    out.children.clear();
    for (const Node& child : node.children) {
        Node flat = flattened(child);
        if (node.kind == NodeKind::Sequence && flat.kind == NodeKind::Sequence) {
            out.children.insert(out.children.end(), flat.children.begin(), flat.children.end());
        } else {
            out.children.push_back(std::move(flat));
        }
    }
    return out;
}

// Structural equality, spans ignored.
bool same_tree(const Node& a, const Node& b) {
    if (a.kind != b.kind || a.children.size() != b.children.size()) {
        return false;
    }
    if (a.kind == NodeKind::Vertex && !(a.predicate == b.predicate)) {
        return false;
    }
    if (a.kind == NodeKind::Repeat && (a.min != b.min || a.max != b.max)) {
        return false;
    }
    for (std::size_t i = 0; i < a.children.size(); ++i) {
        if (!same_tree(a.children[i], b.children[i])) {
            return false;
        }
    }
    return true;
}

// ---------------------------------------------------------------------------------------------
// 1. The library's vertex predicates agree with the independent vertex matcher.

TEST(DifferentialTest, VertexPredicatesAgreeWithReference) {
    Random rng(0x5eed0001u);
    ExpressionGenerator expressions(rng);
    PathGenerator paths(rng);
    Mismatches mismatches;
    int checks = 0;
    for (int round = 0; round < scaled(2000); ++round) {
        expressions.new_labels();
        const std::string source = expressions.expression(kDepth);
        const std::optional<lpe::Expression> parsed = parse_generated(source);
        ASSERT_TRUE(parsed);
        const lpe::Expression& expression = *parsed;
        std::vector<const lpe::VertexPredicate*> predicates;
        lpe::collect_predicates(expression.root, predicates);
        for (const lpe::VertexPredicate* predicate : predicates) {
            for (int i = 0; i < 12; ++i) {
                const Vertex v = paths.any_vertex();
                ++checks;
                if (predicate->matches(v) != reference_predicate(*predicate, v)) {
                    mismatches.add("VertexPredicate::matches disagrees on " + lpe::format_vertex(v)
                                   + " for " + lpe::to_explicit_string(*predicate) + " (from "
                                   + source + "): library "
                                   + (predicate->matches(v) ? "true" : "false"));
                }
                for (const lpe::VertexTest& test : predicate->any_of) {
                    if (test.matches(v) != reference_vertex_test(test, v)) {
                        mismatches.add("VertexTest::matches disagrees on " + lpe::format_vertex(v)
                                       + " in " + source);
                    }
                    for (const lpe::LabelTest& label : test.labels) {
                        if (label.matches(v) != reference_label_test(label, v)) {
                            mismatches.add("LabelTest::matches disagrees on "
                                           + lpe::format_vertex(v) + " in " + source);
                        }
                    }
                }
            }
        }
    }
    EXPECT_EQ(mismatches.count, 0) << "of " << checks << " vertex checks";
    EXPECT_GT(checks, 10000);
    summary("vertex-predicates", checks, SkipCounter{});
}

// ---------------------------------------------------------------------------------------------
// 2. Compiled expressions and their bound DFAs agree with the reference on well-formed paths.

TEST(DifferentialTest, CompiledMatchesReferenceOnWellFormedPaths) {
    Random rng(0x5eed0002u);
    ExpressionGenerator expressions(rng);
    PathGenerator paths(rng);
    SkipCounter skips;
    Mismatches mismatches;
    int cases = 0;
    int matched = 0;
    for (int round = 0; round < scaled(4000); ++round) {
        expressions.new_labels();
        const std::string source = expressions.expression(kDepth);
        const std::optional<lpe::Expression> parsed = parse_generated(source);
        ASSERT_TRUE(parsed);
        const lpe::Expression& expression = *parsed;
        const std::optional<lpe::CompiledExpression> compiled = compile_or_skip(source, skips);
        if (!compiled) {
            continue;
        }
        std::vector<Path> samples;
        for (int i = 0; i < 10; ++i) {
            samples.push_back(paths.well_formed());
        }
        // Random paths rarely match: add the analyzer's shortest matches (whatever it claims,
        // the reference decides) and near misses, each with one vertex redrawn.
        lpe::Expected<lpe::Analyzer> analyzer = lpe::Analyzer::create({&expression.root});
        if (analyzer) {
            for (const Path& witness : analyzer->shortest_paths(analyzer->language(0), 3)) {
                samples.push_back(witness);
                samples.push_back(paths.near_miss(witness));
            }
        }
        // A kind table holding some unrelated kinds first, so that kind ids are not positions.
        lpe::VertexKindTable kinds;
        for (int i = 0; i < 3; ++i) {
            kinds.intern(paths.any_vertex());
        }
        for (const Path& path : samples) {
            for (const Vertex& v : path) {
                kinds.intern(v);
            }
        }
        const lpe::KindDfa bound = compiled->bind(kinds);
        EXPECT_EQ(bound.kind_count(), kinds.size());
        for (const Path& path : samples) {
            ++cases;
            const bool expected = reference_matches(expression.root, path);
            matched += expected ? 1 : 0;
            const bool actual = compiled->matches(path);
            if (actual != expected) {
                mismatches.add("compile(" + source + ").matches(" + describe(path) + ") is "
                               + (actual ? "true" : "false") + ", reference says "
                               + (expected ? "true" : "false"));
            }
            std::vector<lpe::VertexKindTable::KindId> signature;
            for (const Vertex& v : path) {
                signature.push_back(*kinds.find(v));
            }
            const bool bound_actual = bound.accepts(signature);
            if (bound_actual != expected) {
                mismatches.add("bind() of " + source + " accepts " + describe(path) + ": "
                               + (bound_actual ? "true" : "false") + ", reference says "
                               + (expected ? "true" : "false"));
            }
        }
    }
    EXPECT_EQ(mismatches.count, 0) << "of " << cases << " cases";
    skips.check();
    // The generator must produce both outcomes often enough for the comparison to mean much.
    EXPECT_GT(matched * 20, cases) << matched << " of " << cases << " paths matched";
    EXPECT_LT(matched * 20, cases * 19) << matched << " of " << cases << " paths matched";
    summary("compiled-and-bound", cases, skips, ", " + std::to_string(matched) + " matched");
}

// ---------------------------------------------------------------------------------------------
// 3. Every sub-expression, compiled on its own, agrees with the reference on arbitrary vertex
// sequences (the compiled DFA is over all sequences, not only well-formed paths).

TEST(DifferentialTest, SubExpressionsMatchReferenceOnArbitrarySequences) {
    Random rng(0x5eed0003u);
    ExpressionGenerator expressions(rng);
    PathGenerator paths(rng);
    SkipCounter skips;
    Mismatches mismatches;
    int cases = 0;
    int matched = 0;
    for (int round = 0; round < scaled(1000); ++round) {
        expressions.new_labels();
        const std::string source = expressions.expression(kDepth);
        const std::optional<lpe::Expression> parsed = parse_generated(source);
        ASSERT_TRUE(parsed);
        const lpe::Expression& expression = *parsed;
        std::vector<const Node*> nodes;
        collect_nodes(expression.root, nodes);
        for (const Node* node : nodes) {
            const std::string sub = lpe::to_explicit_string(*node);
            const std::optional<lpe::CompiledExpression> compiled =
                compile_or_skip(lpe::Expression{source, *node}, skips);
            if (!compiled) {
                continue;
            }
            for (int i = 0; i < 6; ++i) {
                const Path path = i == 0 ? Path{} : paths.arbitrary();
                ++cases;
                const bool expected = reference_matches(*node, path);
                matched += expected ? 1 : 0;
                const bool actual = compiled->matches(path);
                if (actual != expected) {
                    mismatches.add("sub-expression " + sub + " of " + source + " on "
                                   + describe(path) + ": compiled " + (actual ? "true" : "false")
                                   + ", reference " + (expected ? "true" : "false"));
                }
            }
        }
    }
    EXPECT_EQ(mismatches.count, 0) << "of " << cases << " cases";
    skips.check();
    EXPECT_GT(matched * 20, cases) << matched << " of " << cases << " sequences matched";
    summary("sub-expressions", cases, skips, ", " + std::to_string(matched) + " matched");
}

// ---------------------------------------------------------------------------------------------
// 4. Boolean laws, evaluated on random well-formed paths through compile(), and checked
// symbolically with compare_expressions.

TEST(DifferentialTest, BooleanLawsHoldOnWellFormedPaths) {
    Random rng(0x5eed0004u);
    ExpressionGenerator expressions(rng);
    PathGenerator paths(rng);
    SkipCounter skips;
    Mismatches mismatches;
    int cases = 0;
    for (int round = 0; round < scaled(500); ++round) {
        expressions.new_labels();
        const std::string e = "(" + expressions.expression(kDepth - 1) + ")";
        const std::string f = "(" + expressions.expression(kDepth - 1) + ")";
        const std::string g = "(" + expressions.expression(kDepth - 1) + ")";
        std::vector<Path> samples;
        for (int i = 0; i < 6; ++i) {
            samples.push_back(paths.well_formed());
        }
        for (const std::string& s : {e, f, g}) {
            const std::optional<lpe::Expression> parsed = parse_generated(s);
            ASSERT_TRUE(parsed);
            // A path each operand matches, if any, and a near miss.
            lpe::Expected<lpe::Analyzer> analyzer = lpe::Analyzer::create({&parsed->root});
            if (analyzer) {
                if (std::optional<Path> witness = analyzer->shortest_path(analyzer->language(0))) {
                    samples.push_back(*witness);
                    samples.push_back(paths.near_miss(*witness));
                }
            }
        }
        // Pairs of expressions that must match the same paths; "" stands for "none", "*" for
        // "every well-formed path".
        const std::vector<std::pair<std::string, std::string>> laws = {
            {"^(" + e + "|" + f + ")", "^" + e + "&^" + f},
            {"^(" + e + "&" + f + ")", "^" + e + "|^" + f},
            {e + "-" + f, e + "&^" + f},
            {e + "|^" + e, "*"},
            {e + "&^" + e, ""},
            {"^^" + e, e},
            {"(" + e + "-" + f + ")-" + g, e + "-(" + f + "|" + g + ")"},
            {e + "-" + f + "-" + g, e + "-(" + f + "|" + g + ")"},
            {e + "&(" + f + "|" + g + ")", "(" + e + "&" + f + ")|(" + e + "&" + g + ")"},
        };
        for (const auto& [left, right] : laws) {
            const std::optional<lpe::CompiledExpression> a = compile_or_skip(left, skips);
            std::optional<lpe::CompiledExpression> b;
            if (right != "" && right != "*") {
                b = compile_or_skip(right, skips);
                if (!b) {
                    continue;
                }
            }
            if (!a) {
                continue;
            }
            for (const Path& path : samples) {
                ++cases;
                const bool lhs = a->matches(path);
                const bool rhs = b ? b->matches(path) : right == "*";
                if (lhs != rhs) {
                    mismatches.add("law broken on " + describe(path) + ": " + left + " gives "
                                   + (lhs ? "true" : "false") + ", "
                                   + (right.empty() ? "(nothing)" : right) + " gives "
                                   + (rhs ? "true" : "false"));
                }
                const bool reference = reference_matches(a->expression().root, path);
                if (lhs != reference) {
                    mismatches.add("compile(" + left + ") disagrees with the reference on "
                                   + describe(path));
                }
            }
        }
    }
    EXPECT_EQ(mismatches.count, 0) << "of " << cases << " cases";
    skips.check();
    summary("boolean-laws", cases, skips);
}

TEST(DifferentialTest, BooleanLawsHoldSymbolically) {
    Random rng(0x5eed0005u);
    ExpressionGenerator expressions(rng);
    SkipCounter skips;
    Mismatches mismatches;
    int cases = 0;
    for (int round = 0; round < scaled(600); ++round) {
        expressions.new_labels();
        const std::string e = "(" + expressions.expression(kDepth - 1) + ")";
        const std::string f = "(" + expressions.expression(kDepth - 1) + ")";
        const std::vector<std::pair<std::string, std::string>> laws = {
            {e + "-" + f, e + "&^" + f},
            {e + "|^" + e, "C.*"},
            {"^(" + e + "|" + f + ")", "^" + e + "&^" + f},
        };
        for (const auto& [left, right] : laws) {
            const std::optional<lpe::Expression> a = parse_generated(left);
            const std::optional<lpe::Expression> b = parse_generated(right);
            ASSERT_TRUE(a && b);
            ++skips.attempts;
            ++cases;
            const lpe::Expected<lpe::EquivalenceResult> result = lpe::compare_expressions(*a, *b);
            if (!result) {
                if (is_too_many_states(result.errors())) {
                    ++skips.skipped;
                } else {
                    ADD_FAILURE() << "compare_expressions failed on " << left << " and " << right
                                  << ": " << result.errors().front().message;
                }
                continue;
            }
            if (!result->equivalent) {
                std::string witness;
                if (result->only_in_first) {
                    witness += " only in the first: " + describe(*result->only_in_first);
                }
                if (result->only_in_second) {
                    witness += " only in the second: " + describe(*result->only_in_second);
                }
                mismatches.add(left + " and " + right + " are not equivalent:" + witness);
            }
        }
    }
    EXPECT_EQ(mismatches.count, 0) << "of " << cases << " comparisons";
    skips.check();
    summary("boolean-laws-symbolic", cases, skips);
}

// ---------------------------------------------------------------------------------------------
// 5. Static analysis: witnesses are real, and equivalence agrees with the reference.

TEST(DifferentialTest, AnalysisAgreesWithReference) {
    Random rng(0x5eed0006u);
    ExpressionGenerator expressions(rng);
    PathGenerator paths(rng);
    SkipCounter skips;
    Mismatches mismatches;
    int cases = 0;
    int equivalent_pairs = 0;
    for (int round = 0; round < scaled(1000); ++round) {
        expressions.new_labels();
        const std::string source_e = expressions.expression(kDepth);
        // Some pairs are related (a law, or a near-copy), so that equivalent pairs occur.
        std::string source_f;
        switch (round % 3) {
            case 0:
                source_f = expressions.expression(kDepth);
                break;
            case 1:
                source_f = "(" + source_e + ")|(" + expressions.expression(kDepth - 1) + ")";
                break;
            default:
                source_f = "^^(" + source_e + ")";
                break;
        }
        const std::optional<lpe::Expression> parsed_e = parse_generated(source_e);
        const std::optional<lpe::Expression> parsed_f = parse_generated(source_f);
        ASSERT_TRUE(parsed_e && parsed_f);
        const lpe::Expression& e = *parsed_e;
        const lpe::Expression& f = *parsed_f;

        // Shortest paths of e are well formed and match e.
        ++skips.attempts;
        lpe::Expected<lpe::Analyzer> analyzer = lpe::Analyzer::create({&e.root});
        if (!analyzer) {
            if (is_too_many_states(analyzer.errors())) {
                ++skips.skipped;
            } else {
                ADD_FAILURE() << "Analyzer::create failed on " << source_e;
            }
            continue;
        }
        for (const Path& witness : analyzer->shortest_paths(analyzer->language(0), 4)) {
            ++cases;
            if (!lpe::is_well_formed(witness) || !reference_matches(e.root, witness)) {
                mismatches.add("shortest path " + describe(witness) + " of " + source_e
                               + " does not match it");
            }
        }
        const bool empty = analyzer->language(0).empty();
        for (int i = 0; i < 6 && empty; ++i) {
            const Path path = paths.well_formed(true);
            ++cases;
            if (reference_matches(e.root, path)) {
                mismatches.add(source_e + " is empty to the analyzer, but matches "
                               + describe(path));
            }
        }

        ++skips.attempts;
        const lpe::Expected<lpe::EquivalenceResult> result = lpe::compare_expressions(e, f);
        if (!result) {
            if (is_too_many_states(result.errors())) {
                ++skips.skipped;
            } else {
                ADD_FAILURE() << "compare_expressions failed on " << source_e << " and "
                              << source_f;
            }
            continue;
        }
        if (result->equivalent) {
            ++equivalent_pairs;
            for (int i = 0; i < 8; ++i) {
                const Path path = paths.well_formed(true);
                ++cases;
                if (reference_matches(e.root, path) != reference_matches(f.root, path)) {
                    mismatches.add(source_e + " and " + source_f
                                   + " are equivalent to compare_expressions, but differ on "
                                   + describe(path));
                }
            }
            continue;
        }
        ++cases;
        if (!result->only_in_first && !result->only_in_second) {
            mismatches.add(source_e + " and " + source_f + " differ without a witness");
        }
        if (result->only_in_first
            && (!reference_matches(e.root, *result->only_in_first)
                || reference_matches(f.root, *result->only_in_first))) {
            mismatches.add("witness " + describe(*result->only_in_first) + " is not only in "
                           + source_e + " (versus " + source_f + ")");
        }
        if (result->only_in_second
            && (reference_matches(e.root, *result->only_in_second)
                || !reference_matches(f.root, *result->only_in_second))) {
            mismatches.add("witness " + describe(*result->only_in_second) + " is not only in "
                           + source_f + " (versus " + source_e + ")");
        }
    }
    EXPECT_EQ(mismatches.count, 0) << "of " << cases << " cases";
    EXPECT_GT(equivalent_pairs, 100);
    skips.check();
    summary("analysis", cases, skips,
            ", " + std::to_string(equivalent_pairs) + " equivalent pairs");
}

// ---------------------------------------------------------------------------------------------
// 6. The explicit notation parses back to an equivalent expression, and is a fixed point.

// Generated expressions with their explicit forms, parsed back (nullopt when that fails).
struct ExplicitCase {
    std::string source;
    lpe::Expression original;
    std::string explicit_source;
    std::optional<lpe::Expression> reparsed;
    std::string error;  // why explicit_source does not parse
};

std::vector<ExplicitCase> explicit_cases(std::uint32_t seed, int count) {
    Random rng(seed);
    ExpressionGenerator expressions(rng);
    std::vector<ExplicitCase> out;
    for (int round = 0; round < count; ++round) {
        expressions.new_labels();
        ExplicitCase c;
        c.source = expressions.expression(kDepth);
        std::optional<lpe::Expression> parsed = parse_generated(c.source);
        if (!parsed) {
            return {};
        }
        c.original = std::move(*parsed);
        c.explicit_source = lpe::to_explicit_string(c.original.root);
        lpe::Expected<lpe::Expression> reparsed = lpe::parse_expression(c.explicit_source);
        if (reparsed) {
            c.reparsed = std::move(reparsed).value();
        } else {
            c.error = reparsed.errors().front().message;
        }
        out.push_back(std::move(c));
    }
    return out;
}

TEST(DifferentialTest, ExplicitStringParsesBackToAnEquivalentExpression) {
    const std::vector<ExplicitCase> cases = explicit_cases(0x5eed0007u, scaled(1500));
    ASSERT_FALSE(cases.empty());
    Random rng(0x5eed0008u);
    PathGenerator paths(rng);
    SkipCounter skips;
    Mismatches mismatches;
    for (const ExplicitCase& c : cases) {
        if (!c.reparsed) {
            mismatches.add("explicit form " + c.explicit_source + " of " + c.source
                           + " does not parse: " + c.error);
            continue;
        }
        // Symbolically, over the renderer's alphabet.
        ++skips.attempts;
        const lpe::Expected<lpe::EquivalenceResult> result =
            lpe::compare_expressions(c.original, *c.reparsed);
        if (!result) {
            if (is_too_many_states(result.errors())) {
                ++skips.skipped;
            } else {
                ADD_FAILURE() << "compare_expressions failed on " << c.source;
            }
        } else if (!result->equivalent) {
            mismatches.add("explicit form " + c.explicit_source + " of " + c.source
                           + " is not equivalent to it");
        }
        // And by the reference, on any vertices (V and s included).
        for (int i = 0; i < 6; ++i) {
            const Path path = i % 2 == 0 ? paths.well_formed() : paths.arbitrary();
            if (reference_matches(c.original.root, path)
                != reference_matches(c.reparsed->root, path)) {
                mismatches.add("explicit form " + c.explicit_source + " of " + c.source
                               + " differs from it on " + describe(path));
            }
        }
    }
    EXPECT_EQ(mismatches.count, 0) << "of " << cases.size() << " expressions";
    skips.check();
    summary("explicit-equivalent", int(cases.size()), skips);
}

TEST(DifferentialTest, ExplicitStringIsAFixedPoint) {
    const std::vector<ExplicitCase> cases = explicit_cases(0x5eed0007u, scaled(1500));
    ASSERT_FALSE(cases.empty());
    Mismatches mismatches;
    int checked = 0;
    for (const ExplicitCase& c : cases) {
        if (!c.reparsed) {
            continue;  // reported by ExplicitStringParsesBackToAnEquivalentExpression
        }
        ++checked;
        const std::string twice = lpe::to_explicit_string(c.reparsed->root);
        if (twice != c.explicit_source) {
            mismatches.add("explicit(explicit(x)) != explicit(x) for x = " + c.source + ": "
                           + c.explicit_source + " then " + twice);
        }
    }
    EXPECT_EQ(mismatches.count, 0) << "of " << checked << " expressions";
    summary("explicit-fixed-point", checked, SkipCounter{});
}

TEST(DifferentialTest, ExplicitStringParsesBackToTheSameTree) {
    // expression.h: "The result parses back to the same tree" (up to nested concatenations).
    const std::vector<ExplicitCase> cases = explicit_cases(0x5eed0007u, scaled(1500));
    ASSERT_FALSE(cases.empty());
    Mismatches mismatches;
    int checked = 0;
    for (const ExplicitCase& c : cases) {
        if (!c.reparsed) {
            continue;  // reported by ExplicitStringParsesBackToAnEquivalentExpression
        }
        ++checked;
        if (!same_tree(flattened(c.original.root), flattened(c.reparsed->root))) {
            mismatches.add("explicit form " + c.explicit_source + " of " + c.source
                           + " parses to a different tree");
        }
    }
    EXPECT_EQ(mismatches.count, 0) << "of " << checked << " expressions";
    summary("explicit-same-tree", checked, SkipCounter{});
}

// ---------------------------------------------------------------------------------------------
// The reference matcher itself, on hand-checked cases, so that agreement above means something.

TEST(DifferentialTest, ReferenceMatcherSanity) {
    const auto path = [](const char* text) {
        lpe::Expected<Path> parsed = lpe::parse_path(text);
        EXPECT_TRUE(parsed.has_value()) << text;
        return parsed ? std::move(parsed).value() : Path{};
    };
    const auto matches = [](const char* source, const Path& p) {
        lpe::Expected<lpe::Expression> parsed = lpe::parse_expression(source);
        EXPECT_TRUE(parsed.has_value()) << source;
        return parsed && reference_matches(parsed->root, p);
    };
    const Path crl = path("C R:D L");
    const Path ctrl = path("C T:S R:G:o=a:m=1:lobe=coat L:o=b");
    EXPECT_TRUE(matches("C.*", crl));
    EXPECT_TRUE(matches("CRL", crl));
    EXPECT_FALSE(matches("CTL", crl));
    EXPECT_TRUE(matches("C<RD>L", crl));
    EXPECT_FALSE(matches("C<RG>L", crl));
    EXPECT_TRUE(matches("C.'a'L", path("C R:D:o=a L")));
    EXPECT_FALSE(matches("C.[^'a']L", path("C R:D:o=a L")));
    EXPECT_TRUE(matches("C.[^'a']L", crl));
    EXPECT_TRUE(matches("C T R'm1''mcoat' L'b'", ctrl));
    EXPECT_FALSE(matches("C T R'msheen' L", ctrl));
    EXPECT_TRUE(matches("(C.*)-(C.'mcoat'.*)", crl));
    EXPECT_FALSE(matches("(C.*)-(C.*'mcoat'.*)", ctrl));
    EXPECT_TRUE(matches("^(CRL)", ctrl));
    EXPECT_FALSE(matches("^(C.*)", ctrl));
    EXPECT_TRUE(matches("C(.{0})*.{2}", crl));
    EXPECT_TRUE(matches("C(R?)*L", crl));
    EXPECT_TRUE(matches("C.{1,3}", ctrl));
    EXPECT_FALSE(matches("C.{1,2}", ctrl));
    EXPECT_TRUE(matches("C.{2,}", ctrl));
    EXPECT_TRUE(matches("C.*&.*L", crl));
    EXPECT_FALSE(matches("C.*&.*O", crl));
    EXPECT_TRUE(matches("C(^T)L", crl));
    EXPECT_TRUE(matches("C(^T)L", ctrl));  // ^T matches "T:S R:G" (two vertices are not T)
    EXPECT_FALSE(matches("C(^(T.))L", ctrl));
    EXPECT_TRUE(matches("C[<L.>O]", path("C O")));
    EXPECT_TRUE(matches("C{0}", Path{}));
}

}  // namespace
