// Reading and writing paths in the debug notation (see lpe/path_notation.h).
#include "lpe/path_notation.h"

namespace lpe {

namespace {

Diagnostic path_error(std::string message,
                      std::size_t offset,
                      std::size_t length,
                      std::vector<std::string> notes = {}) {
    return Diagnostic{Severity::Error,
                      ErrorKind::BadPath,
                      std::move(message),
                      {offset, length},
                      std::move(notes)};
}

bool is_space(char c) {
    return c == ' ' || c == '\t' || c == '\n' || c == '\r';
}

// Parses the vertex in text[begin, end), reporting positions relative to the whole text.
Expected<Vertex> parse_vertex_at(std::string_view text, std::size_t begin, std::size_t end) {
    Vertex v;
    std::vector<std::pair<std::size_t, std::size_t>> fields;  // [start, end) of each field
    for (std::size_t i = begin; i <= end; ++i) {
        if (i == end || text[i] == ':') {
            const std::size_t start = fields.empty() ? begin : fields.back().second + 1;
            fields.emplace_back(start, i);
        }
    }
    auto field = [&](std::size_t k) {
        return text.substr(fields[k].first, fields[k].second - fields[k].first);
    };

    const std::string_view event_text = field(0);
    const std::optional<EventType> event =
        event_text.size() == 1 ? event_from_letter(event_text[0]) : std::nullopt;
    if (!event) {
        return path_error("'" + std::string(event_text) + "' is not an event type", fields[0].first,
                          std::max<std::size_t>(1, event_text.size()),
                          {"a vertex starts with one of C R T V L O B"});
    }
    v.event = *event;

    std::size_t k = 1;
    if (has_scatter(v.event)) {
        const std::string_view s = k < fields.size() ? field(k) : std::string_view();
        const auto scatter = s.size() == 1 ? scatter_from_letter(s[0]) : std::nullopt;
        if (!scatter) {
            return path_error(
                std::string("a ")
                    + (v.event == EventType::Reflection ? "reflection" : "transmission")
                    + " vertex needs a scattering type",
                k < fields.size() ? fields[k].first : end, k < fields.size() ? s.size() : 0,
                {std::string("write ") + event_letter(v.event) + ":D, :G, :S or :s"});
        }
        v.scatter = *scatter;
        ++k;
    }
    bool seen_object = false;
    bool seen_material = false;
    for (; k < fields.size(); ++k) {
        const std::string_view f = field(k);
        const std::size_t at = fields[k].first;
        if (f.size() == 1 && scatter_from_letter(f[0])) {
            return path_error(
                std::string("'") + event_letter(v.event) + "' vertices have no scattering type", at,
                1);
        }
        if (f == "delta") {
            if (v.event != EventType::Light) {
                return path_error("only a light (L) can be a delta light", at, f.size());
            }
            v.delta_light = true;
            continue;
        }
        const std::size_t eq = f.find('=');
        const std::string_view key = f.substr(0, eq);
        const std::string_view value =
            eq == std::string_view::npos ? std::string_view() : f.substr(eq + 1);
        if (eq == std::string_view::npos || value.empty()) {
            return path_error("expected o=NAME, m=NAME, lobe=coat, lobe=sheen or delta, found '"
                                  + std::string(f) + "'",
                              at, std::max<std::size_t>(1, f.size()));
        }
        if (key == "o") {
            if (seen_object) {
                return path_error("a vertex has at most one object label", at, f.size());
            }
            seen_object = true;
            v.object_label = std::string(value);
        } else if (key == "m") {
            if (seen_material) {
                return path_error("a vertex has at most one material label", at, f.size());
            }
            seen_material = true;
            v.material_label = std::string(value);
        } else if (key == "lobe") {
            if (v.lobe != Lobe::None) {
                return path_error("a vertex has at most one lobe label", at, f.size());
            }
            const std::optional<Lobe> lobe = lobe_from_name(value);
            if (!lobe) {
                return path_error("unknown lobe '" + std::string(value) + "'", at + eq + 1,
                                  value.size(), {"the lobe labels are coat and sheen"});
            }
            v.lobe = *lobe;
        } else {
            return path_error("unknown field '" + std::string(key) + "'", at, key.size(),
                              {"fields are o=NAME, m=NAME, lobe=coat|sheen and delta"});
        }
    }
    return v;
}

}  // namespace

Expected<Vertex> parse_vertex(std::string_view text) {
    return parse_vertex_at(text, 0, text.size());
}

Expected<Path> parse_path(std::string_view text) {
    Path path;
    std::vector<std::size_t> starts;
    std::size_t i = 0;
    while (i < text.size()) {
        if (is_space(text[i])) {
            ++i;
            continue;
        }
        std::size_t end = i;
        while (end < text.size() && !is_space(text[end])) {
            ++end;
        }
        Expected<Vertex> v = parse_vertex_at(text, i, end);
        if (!v) {
            return v.errors();
        }
        path.push_back(std::move(v).value());
        starts.push_back(i);
        i = end;
    }
    // Whole paths only: camera first, emitter last, scattering vertices between.
    if (path.empty()) {
        return path_error("the path is empty", 0, 0,
                          {"a path runs from the camera to an emitter, as in C R:D L"});
    }
    if (path.front().event != EventType::Camera) {
        return path_error("a path starts at the camera (C)", starts.front(), 1);
    }
    for (std::size_t k = 1; k < path.size(); ++k) {
        const EventType e = path[k].event;
        const bool last = k + 1 == path.size();
        if (e == EventType::Camera) {
            return path_error("the camera (C) can only start a path", starts[k], 1);
        }
        if (is_emitter_event(e) && !last) {
            return path_error(
                std::string("the emitter '") + event_letter(e) + "' must end the path", starts[k],
                1);
        }
    }
    if (!is_emitter_event(path.back().event)) {
        return path_error("a path ends at an emitter (L, O or B)", text.size(), 0,
                          {"the last vertex here is '" + format_vertex(path.back()) + "'"});
    }
    return path;
}

std::string format_vertex(const Vertex& v) {
    std::string out(1, event_letter(v.event));
    if (v.scatter != Scatter::None) {
        out += ':';
        out += scatter_letter(v.scatter);
    }
    if (!v.object_label.empty()) {
        out += ":o=" + v.object_label;
    }
    if (!v.material_label.empty()) {
        out += ":m=" + v.material_label;
    }
    if (v.lobe != Lobe::None) {
        out += ":lobe=" + std::string(lobe_name(v.lobe));
    }
    if (v.delta_light) {
        out += ":delta";
    }
    return out;
}

std::string format_path(const Path& path) {
    std::string out;
    for (std::size_t i = 0; i < path.size(); ++i) {
        out += (i > 0 ? " " : "") + format_vertex(path[i]);
    }
    return out;
}

std::string format_key(const PathKey& key, const VertexKindTable& kinds) {
    std::string out = "C";
    for (KindId k : key.prefix) {
        out += " " + format_vertex(kinds[k]);
    }
    if (!key.exact()) {
        out += " (" + std::to_string(key.middle_length)
               + (key.middle_length == 1 ? " vertex " : " vertices ")
               + (key.middle.size() == 1 ? "of " : "among ");
        for (std::size_t i = 0; i < key.middle.size(); ++i) {
            out += (i > 0 ? ", " : "") + format_vertex(kinds[key.middle[i]]);
        }
        out += ") " + format_vertex(kinds[KindId(key.last)]);
    }
    return out + " " + format_vertex(kinds[key.emitter]);
}

std::optional<PathKey> key_of_path(const Path& path, const VertexKindTable& kinds, int k) {
    if (path.size() < 2) {
        return std::nullopt;
    }
    std::vector<KindId> scattering;
    for (std::size_t i = 1; i + 1 < path.size(); ++i) {
        const std::optional<KindId> id = kinds.find(path[i]);
        if (!id) {
            return std::nullopt;
        }
        scattering.push_back(*id);
    }
    const std::optional<KindId> emitter = kinds.find(path.back());
    if (!emitter) {
        return std::nullopt;
    }
    return make_key(scattering.data(), scattering.size(), *emitter, k);
}

}  // namespace lpe
