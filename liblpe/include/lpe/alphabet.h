// The event alphabet: what one path vertex carries that a light path expression can see.
//
// A path runs from the camera to an emitter: C v1 v2 ... vn E. Each vertex has an event type,
// a scattering type (reflection and transmission vertices only) and at most one label of each
// kind: object, material and lobe. A quoted label in an expression matches a vertex carrying
// that string among its label strings: the object label as is, "m" + the material label, and
// "m" + the lobe name ("mcoat", "msheen"). A vertex kind is one distinct combination of these
// fields; a scene has tens of them, interned to small integers by VertexKindTable.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace lpe {

enum class EventType : std::uint8_t {
    Camera,        ///< C
    Reflection,    ///< R
    Transmission,  ///< T
    Volume,        ///< V (accepted by the language, never produced by the renderer)
    Light,         ///< L: a light source (punctual, or an emissive surface declared a light)
    Object,        ///< O: an emissive object that is not a light
    Background,    ///< B: the environment
};
constexpr int kEventTypeCount = 7;

enum class Scatter : std::uint8_t {
    None,      ///< C, V, L, O and B vertices have no scattering type
    Diffuse,   ///< D
    Glossy,    ///< G (rough specular)
    Singular,  ///< S (delta)
    Straight,  ///< s (pass-through: cut-outs, null surfaces)
};
constexpr int kScatterCount = 5;

/// The layer of a layered material a vertex's lobe belongs to.
enum class Lobe : std::uint8_t { None, Coat, Sheen };

/// The letter of an event type ('C', 'R', ...), and back (nullopt for other characters).
char event_letter(EventType event);
std::optional<EventType> event_from_letter(char c);
/// The letter of a scattering type ('D', 'G', 'S', 's'; '\0' for None), and back.
char scatter_letter(Scatter scatter);
std::optional<Scatter> scatter_from_letter(char c);
/// "coat", "sheen" ("" for None), and back.
std::string_view lobe_name(Lobe lobe);
std::optional<Lobe> lobe_from_name(std::string_view name);

/// True for R, T and V: the vertices between the camera and the emitter.
constexpr bool is_scattering_event(EventType e) {
    return e == EventType::Reflection || e == EventType::Transmission || e == EventType::Volume;
}
/// True for L, O and B: the vertices a path ends on.
constexpr bool is_emitter_event(EventType e) {
    return e == EventType::Light || e == EventType::Object || e == EventType::Background;
}
/// True where a scattering type is meaningful (R and T).
constexpr bool has_scatter(EventType e) {
    return e == EventType::Reflection || e == EventType::Transmission;
}

/// One path vertex as the language sees it.
struct Vertex {
    EventType event = EventType::Camera;
    Scatter scatter = Scatter::None;
    std::string object_label;    ///< node extras.lpe_label; a light's label on L vertices
    std::string material_label;  ///< material extras.lpe_label, matched as "m" + label
    Lobe lobe = Lobe::None;      ///< coat or sheen layer, matched as "mcoat" / "msheen"
    bool delta_light = false;    ///< L only: a point, spot or directional light

    /// Whether `label` is one of this vertex's label strings (see the file comment).
    bool has_label(std::string_view label) const;
    /// The number of labels the vertex carries (0 to 3).
    int label_count() const;

    friend bool operator==(const Vertex& a, const Vertex& b);
    friend bool operator!=(const Vertex& a, const Vertex& b) { return !(a == b); }
    friend bool operator<(const Vertex& a, const Vertex& b);
};

/// Interns vertices to dense kind ids in first-seen order. Not thread-safe for writes.
class VertexKindTable {
public:
    using KindId = std::uint16_t;
    static constexpr std::size_t kMaxKinds = 65535;

    /// The id of `v`, adding it if new; nullopt once kMaxKinds kinds exist.
    std::optional<KindId> intern(const Vertex& v);
    /// The id of `v` if it has one.
    std::optional<KindId> find(const Vertex& v) const;

    const Vertex& operator[](KindId id) const { return m_kinds[id]; }
    std::size_t size() const { return m_kinds.size(); }
    const std::vector<Vertex>& kinds() const { return m_kinds; }

private:
    static std::string key_of(const Vertex& v);
    std::vector<Vertex> m_kinds;
    std::unordered_map<std::string, KindId> m_ids;
};

/// A path as a sequence of vertices (the debug notation's value).
using Path = std::vector<Vertex>;

/// Whether `path` is well formed: C, then R/T/V vertices, then exactly one L, O or B.
bool is_well_formed(const Path& path);

}  // namespace lpe
