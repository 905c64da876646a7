// Finite alphabets of representative vertices, and their classes under a set of predicates.
#include "lpe/automaton.h"

#include <algorithm>
#include <set>
#include <tuple>

namespace lpe {

LetterClasses::LetterClasses(const std::vector<Vertex>& vertices,
                             std::vector<VertexPredicate> predicates)
    : m_predicates(std::move(predicates)) {
    for (const Vertex& v : vertices) {
        auto [it, inserted] =
            m_class_of_signature.emplace(signature_of(v), int(m_representatives.size()));
        if (inserted) {
            m_representatives.push_back(v);
        }
    }
}

std::string LetterClasses::signature_of(const Vertex& v) const {
    std::string signature(m_predicates.size(), '0');
    for (std::size_t i = 0; i < m_predicates.size(); ++i) {
        if (m_predicates[i].matches(v)) {
            signature[i] = '1';
        }
    }
    return signature;
}

int LetterClasses::class_of(const Vertex& v) const {
    auto it = m_class_of_signature.find(signature_of(v));
    return it == m_class_of_signature.end() ? -1 : it->second;
}

namespace {

void collect_labels(const Node& node, std::set<std::string>& out) {
    if (node.kind == NodeKind::Vertex) {
        for (const VertexTest& test : node.predicate.any_of) {
            for (const LabelTest& labels : test.labels) {
                out.insert(labels.labels.begin(), labels.labels.end());
            }
        }
    }
    for (const Node& child : node.children) {
        collect_labels(child, out);
    }
}

}  // namespace

std::vector<std::string> mentioned_labels(const Node& node) {
    std::set<std::string> labels;
    collect_labels(node, labels);
    return {labels.begin(), labels.end()};
}

std::vector<Vertex> enumerate_vertices(const std::vector<std::string>& labels,
                                       VertexUniverse universe) {
    // A quoted label can only be told apart from "no label" by the labels that equal it, so
    // the mentioned labels (plus none) stand for every label a scene may use.
    const bool renderer = universe == VertexUniverse::Renderer;
    std::vector<std::string> objects{""};
    std::vector<std::string> materials{""};
    std::vector<Lobe> lobes{Lobe::None};
    for (const std::string& label : labels) {
        objects.push_back(label);
        if (label.size() >= 2 && label[0] == 'm') {
            const std::string material = label.substr(1);
            if (lobe_from_name(material)) {
                lobes.push_back(*lobe_from_name(material));
            }
            // The scene loader refuses material labels "coat" and "sheen" (reserved).
            if (!renderer || !lobe_from_name(material)) {
                materials.push_back(material);
            }
        }
    }

    std::vector<Vertex> out;
    for (int e = 0; e < kEventTypeCount; ++e) {
        const auto event = EventType(e);
        if (renderer && event == EventType::Volume) {
            continue;
        }
        std::vector<Scatter> scatters{Scatter::None};
        if (has_scatter(event)) {
            scatters = {Scatter::Diffuse, Scatter::Glossy, Scatter::Singular};
            if (!renderer) {
                scatters.push_back(Scatter::Straight);
            }
        }
        // What the renderer labels: surfaces get all three, lights their own label only.
        const bool unlabelled =
            renderer && (event == EventType::Camera || event == EventType::Background);
        const bool object_only = renderer && event == EventType::Light;
        for (Scatter scatter : scatters) {
            for (const std::string& object : unlabelled ? std::vector<std::string>{""} : objects) {
                for (const std::string& material :
                     unlabelled || object_only ? std::vector<std::string>{""} : materials) {
                    for (Lobe lobe : lobes) {
                        // Coat and sheen are specular layers on reflection vertices.
                        if (renderer && lobe != Lobe::None
                            && (event != EventType::Reflection || scatter == Scatter::Diffuse)) {
                            continue;
                        }
                        out.push_back(Vertex{event, scatter, object, material, lobe, false});
                    }
                }
            }
        }
    }
    std::stable_sort(out.begin(), out.end(), [](const Vertex& a, const Vertex& b) {
        return std::make_tuple(a.label_count(), a.event, a.scatter)
               < std::make_tuple(b.label_count(), b.event, b.scatter);
    });
    return out;
}

Dfa well_formed_paths(const LetterClasses& classes) {
    // States: 0 before the camera, 1 between camera and emitter, 2 after the emitter, 3 dead.
    const std::size_t n = classes.size();
    std::vector<Dfa::State> table(4 * n, 3);
    for (std::size_t c = 0; c < n; ++c) {
        const EventType e = classes.representative(c).event;
        if (e == EventType::Camera) {
            table[0 * n + c] = 1;
        }
        if (is_scattering_event(e)) {
            table[1 * n + c] = 1;
        }
        if (is_emitter_event(e)) {
            table[1 * n + c] = 2;
        }
    }
    return Dfa(n, 0, std::move(table), {false, false, true, false}).minimised();
}

}  // namespace lpe
