// Matching single vertices against predicates, and printing trees in the explicit notation.
#include "lpe/expression.h"

#include <bitset>

namespace lpe {

bool LabelTest::matches(const Vertex& v) const {
    bool any = false;
    for (const std::string& label : labels) {
        if (v.has_label(label)) {
            any = true;
            break;
        }
    }
    return mode == Mode::AnyOf ? any : !any;
}

bool VertexTest::matches(const Vertex& v) const {
    if ((events & event_bit(v.event)) == 0 || (scatters & scatter_bit(v.scatter)) == 0) {
        return false;
    }
    for (const LabelTest& test : labels) {
        if (!test.matches(v)) {
            return false;
        }
    }
    return true;
}

bool VertexTest::satisfiable() const {
    constexpr std::uint8_t kScattering = kAllScatters & ~scatter_bit(Scatter::None);
    for (int e = 0; e < kEventTypeCount; ++e) {
        if ((events & (1u << e)) == 0) {
            continue;
        }
        const bool scatters_ok = has_scatter(EventType(e))
                                     ? (scatters & kScattering) != 0
                                     : (scatters & scatter_bit(Scatter::None)) != 0;
        if (scatters_ok) {
            return true;
        }
    }
    return false;
}

bool VertexPredicate::matches(const Vertex& v) const {
    for (const VertexTest& test : any_of) {
        if (test.matches(v)) {
            return true;
        }
    }
    return false;
}

namespace {

std::string quoted(const std::string& label) {
    return "'" + label + "'";
}

std::string event_mask_string(std::uint8_t mask) {
    if (mask == kAllEvents) {
        return ".";
    }
    const auto count = std::bitset<8>(mask).count();
    if (count == 1) {
        for (int e = 0; e < kEventTypeCount; ++e) {
            if (mask == (1u << e)) {
                return std::string(1, event_letter(EventType(e)));
            }
        }
    }
    // List whichever side is shorter: the members, or the complement.
    const bool negate = count > std::size_t(kEventTypeCount) / 2;
    std::string out = negate ? "[^" : "[";
    for (int e = 0; e < kEventTypeCount; ++e) {
        if (((mask >> e) & 1u) != unsigned(negate)) {
            out += event_letter(EventType(e));
        }
    }
    return out + "]";
}

std::string scatter_mask_string(std::uint8_t mask) {
    if (mask == kAllScatters) {
        return ".";
    }
    // Masks that include "no scattering type" only come from negated sets: print them so.
    const bool negate = (mask & scatter_bit(Scatter::None)) != 0;
    std::string letters;
    for (int s = 1; s < kScatterCount; ++s) {
        if (((mask >> s) & 1u) != unsigned(negate)) {
            letters += scatter_letter(Scatter(s));
        }
    }
    if (!negate && letters.size() == 1) {
        return letters;
    }
    return (negate ? "[^" : "[") + letters + "]";
}

std::string label_test_string(const LabelTest& test) {
    if (test.mode == LabelTest::Mode::AnyOf && test.labels.size() == 1) {
        return quoted(test.labels[0]);
    }
    std::string out = test.mode == LabelTest::Mode::NoneOf ? "[^" : "[";
    for (const std::string& label : test.labels) {
        out += quoted(label);
    }
    return out + "]";
}

std::string vertex_test_string(const VertexTest& test) {
    // Events without a scattering type (C V L O B, alone or in a set) read best bare.
    const std::string events = event_mask_string(test.events);
    constexpr std::uint8_t kScattering =
        event_bit(EventType::Reflection) | event_bit(EventType::Transmission);
    if (test.labels.empty() && test.scatters == kAllScatters
        && (test.events == kAllEvents || (test.events & kScattering) == 0)) {
        return events;
    }
    std::string out = "<" + events + scatter_mask_string(test.scatters);
    for (const LabelTest& label : test.labels) {
        out += label_test_string(label);
    }
    return out + ">";
}

bool is_atom(const Node& node) {
    return node.kind == NodeKind::Vertex;
}

std::string joined(const Node& node, const char* op) {
    std::string out;
    for (std::size_t i = 0; i < node.children.size(); ++i) {
        if (i > 0) {
            out += op;
        }
        const Node& child = node.children[i];
        const bool bracket = child.kind != NodeKind::Vertex && child.kind != NodeKind::Repeat
                             && child.kind != NodeKind::Complement;
        out += bracket ? "(" + to_explicit_string(child) + ")" : to_explicit_string(child);
    }
    return out;
}

}  // namespace

namespace {

bool only_events(const VertexTest& t) {
    return t.labels.empty() && t.scatters == kAllScatters && t.events != kAllEvents;
}
bool only_scatters(const VertexTest& t) {
    return t.labels.empty() && t.events == kAllEvents && t.scatters != kAllScatters
           && (t.scatters & scatter_bit(Scatter::None)) == 0;
}
bool only_labels(const VertexTest& t) {
    return t.events == kAllEvents && t.scatters == kAllScatters && t.labels.size() == 1
           && t.labels[0].mode == LabelTest::Mode::AnyOf;
}

std::string letters_of(const VertexTest& t) {
    std::string letters;
    if (only_events(t)) {
        for (int e = 0; e < kEventTypeCount; ++e) {
            if ((t.events >> e) & 1u) {
                letters += event_letter(EventType(e));
            }
        }
    } else if (only_scatters(t)) {
        for (int s = 1; s < kScatterCount; ++s) {
            if ((t.scatters >> s) & 1u) {
                letters += scatter_letter(Scatter(s));
            }
        }
    } else {
        for (const std::string& label : t.labels[0].labels) {
            letters += quoted(label);
        }
    }
    return letters;
}

}  // namespace

VertexPredicate canonical_union(const std::vector<VertexTest>& members) {
    VertexTest events;
    events.events = 0;
    VertexTest scatters;
    scatters.scatters = 0;
    VertexTest labels;
    labels.labels.push_back(LabelTest{});
    std::vector<VertexTest> others;
    for (const VertexTest& t : members) {
        if (only_events(t)) {
            events.events |= t.events;
        } else if (only_scatters(t)) {
            scatters.scatters |= t.scatters;
        } else if (only_labels(t)) {
            const std::vector<std::string>& l = t.labels[0].labels;
            labels.labels[0].labels.insert(labels.labels[0].labels.end(), l.begin(), l.end());
        } else {
            others.push_back(t);
        }
    }
    VertexPredicate out;
    if (events.events != 0) {
        out.any_of.push_back(events);
    }
    if (scatters.scatters != 0) {
        out.any_of.push_back(scatters);
    }
    if (!labels.labels[0].labels.empty()) {
        out.any_of.push_back(labels);
    }
    out.any_of.insert(out.any_of.end(), others.begin(), others.end());
    return out;
}

std::string to_explicit_string(const VertexPredicate& predicate) {
    const VertexPredicate canonical = canonical_union(predicate.any_of);
    if (canonical.any_of.size() == 1) {
        return vertex_test_string(canonical.any_of[0]);
    }
    // A set lists letters and labels bare (a set cannot hold a set); other members are tuples.
    std::string out = "[";
    for (const VertexTest& test : canonical.any_of) {
        if (only_events(test) || only_scatters(test) || only_labels(test)) {
            out += letters_of(test);
            continue;
        }
        out += "<" + event_mask_string(test.events) + scatter_mask_string(test.scatters);
        for (const LabelTest& label : test.labels) {
            out += label_test_string(label);
        }
        out += ">";
    }
    return out + "]";
}

std::string to_explicit_string(const Node& node) {
    switch (node.kind) {
        case NodeKind::Vertex:
            return to_explicit_string(node.predicate);
        case NodeKind::Sequence: {
            std::string out;
            for (std::size_t i = 0; i < node.children.size(); ++i) {
                const Node& child = node.children[i];
                const bool bracket = child.kind == NodeKind::Union
                                     || child.kind == NodeKind::Intersection
                                     || child.kind == NodeKind::Difference;
                out += (i > 0 ? " " : "");
                out += bracket ? "(" + to_explicit_string(child) + ")" : to_explicit_string(child);
            }
            return out;
        }
        case NodeKind::Union:
            return joined(node, " | ");
        case NodeKind::Intersection:
            return joined(node, " & ");
        case NodeKind::Difference:
            return joined(node, " - ");
        case NodeKind::Complement: {
            const Node& child = node.children[0];
            // '^' applies to the unary after it, so ^^e needs no brackets (and gets none, so
            // that the explicit form nests no deeper than the source did).
            return is_atom(child) || child.kind == NodeKind::Complement
                       ? "^" + to_explicit_string(child)
                       : "^(" + to_explicit_string(child) + ")";
        }
        case NodeKind::Repeat: {
            const Node& child = node.children[0];
            std::string out =
                is_atom(child) ? to_explicit_string(child) : "(" + to_explicit_string(child) + ")";
            if (node.min == 0 && node.max == 1) {
                return out + "?";
            }
            if (node.min == 0 && node.max < 0) {
                return out + "*";
            }
            if (node.min == 1 && node.max < 0) {
                return out + "+";
            }
            if (node.max < 0) {
                return out + "{" + std::to_string(node.min) + ",}";
            }
            if (node.min == node.max) {
                return out + "{" + std::to_string(node.min) + "}";
            }
            return out + "{" + std::to_string(node.min) + "," + std::to_string(node.max) + "}";
        }
    }
    return "";
}

void collect_predicates(const Node& node, std::vector<const VertexPredicate*>& out) {
    if (node.kind == NodeKind::Vertex) {
        out.push_back(&node.predicate);
        return;
    }
    for (const Node& child : node.children) {
        collect_predicates(child, out);
    }
}

}  // namespace lpe
