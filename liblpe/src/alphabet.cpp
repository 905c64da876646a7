// Letters of the event alphabet, vertex label matching, and interning of vertex kinds.
#include "lpe/alphabet.h"

#include <tuple>

namespace lpe {

char event_letter(EventType event) {
    switch (event) {
        case EventType::Camera:
            return 'C';
        case EventType::Reflection:
            return 'R';
        case EventType::Transmission:
            return 'T';
        case EventType::Volume:
            return 'V';
        case EventType::Light:
            return 'L';
        case EventType::Object:
            return 'O';
        case EventType::Background:
            return 'B';
    }
    return '?';
}

std::optional<EventType> event_from_letter(char c) {
    switch (c) {
        case 'C':
            return EventType::Camera;
        case 'R':
            return EventType::Reflection;
        case 'T':
            return EventType::Transmission;
        case 'V':
            return EventType::Volume;
        case 'L':
            return EventType::Light;
        case 'O':
            return EventType::Object;
        case 'B':
            return EventType::Background;
        default:
            return std::nullopt;
    }
}

char scatter_letter(Scatter scatter) {
    switch (scatter) {
        case Scatter::None:
            return '\0';
        case Scatter::Diffuse:
            return 'D';
        case Scatter::Glossy:
            return 'G';
        case Scatter::Singular:
            return 'S';
        case Scatter::Straight:
            return 's';
    }
    return '?';
}

std::optional<Scatter> scatter_from_letter(char c) {
    switch (c) {
        case 'D':
            return Scatter::Diffuse;
        case 'G':
            return Scatter::Glossy;
        case 'S':
            return Scatter::Singular;
        case 's':
            return Scatter::Straight;
        default:
            return std::nullopt;
    }
}

std::string_view lobe_name(Lobe lobe) {
    switch (lobe) {
        case Lobe::None:
            return "";
        case Lobe::Coat:
            return "coat";
        case Lobe::Sheen:
            return "sheen";
    }
    return "";
}

std::optional<Lobe> lobe_from_name(std::string_view name) {
    if (name == "coat") {
        return Lobe::Coat;
    }
    if (name == "sheen") {
        return Lobe::Sheen;
    }
    return std::nullopt;
}

bool Vertex::has_label(std::string_view label) const {
    if (!object_label.empty() && label == object_label) {
        return true;
    }
    // Material and lobe labels are matched with the "m" prefix, as V-Ray does.
    if (label.size() < 2 || label[0] != 'm') {
        return false;
    }
    const std::string_view rest = label.substr(1);
    return (!material_label.empty() && rest == material_label)
           || (lobe != Lobe::None && rest == lobe_name(lobe));
}

int Vertex::label_count() const {
    return int(!object_label.empty()) + int(!material_label.empty()) + int(lobe != Lobe::None);
}

bool operator==(const Vertex& a, const Vertex& b) {
    return a.event == b.event && a.scatter == b.scatter && a.object_label == b.object_label
           && a.material_label == b.material_label && a.lobe == b.lobe
           && a.delta_light == b.delta_light;
}

bool operator<(const Vertex& a, const Vertex& b) {
    return std::tie(a.event, a.scatter, a.object_label, a.material_label, a.lobe, a.delta_light)
           < std::tie(b.event, b.scatter, b.object_label, b.material_label, b.lobe, b.delta_light);
}

std::string VertexKindTable::key_of(const Vertex& v) {
    // Fields joined by a byte no label can hold unnoticed: labels are length-prefixed.
    std::string key;
    key += char('0' + int(v.event));
    key += char('0' + int(v.scatter));
    key += char('0' + int(v.lobe));
    key += v.delta_light ? '1' : '0';
    key += std::to_string(v.object_label.size()) + ':' + v.object_label;
    key += std::to_string(v.material_label.size()) + ':' + v.material_label;
    return key;
}

std::optional<VertexKindTable::KindId> VertexKindTable::intern(const Vertex& v) {
    const std::string key = key_of(v);
    if (auto it = m_ids.find(key); it != m_ids.end()) {
        return it->second;
    }
    if (m_kinds.size() >= kMaxKinds) {
        return std::nullopt;
    }
    const auto id = static_cast<KindId>(m_kinds.size());
    m_kinds.push_back(v);
    m_ids.emplace(key, id);
    return id;
}

std::optional<VertexKindTable::KindId> VertexKindTable::find(const Vertex& v) const {
    if (auto it = m_ids.find(key_of(v)); it != m_ids.end()) {
        return it->second;
    }
    return std::nullopt;
}

bool is_well_formed(const Path& path) {
    if (path.size() < 2 || path.front().event != EventType::Camera
        || !is_emitter_event(path.back().event)) {
        return false;
    }
    for (std::size_t i = 1; i + 1 < path.size(); ++i) {
        if (!is_scattering_event(path[i].event)) {
            return false;
        }
    }
    return true;
}

}  // namespace lpe
