// Interning every vertex kind a scene can produce.
#include "render/events.h"

#include "lpe/check.h"

namespace lpe::render {

EventTable::KindId EventTable::intern(const Vertex& v) {
    const std::optional<KindId> id = m_kinds.intern(v);
    LPE_CHECK(id.has_value());  // scenes have tens of kinds; 65535 would be a bug
    return *id;
}

EventTable::EventTable(const Scene& scene) {
    Vertex camera;
    camera.event = EventType::Camera;
    m_camera = intern(camera);
    for (const Mesh& mesh : scene.meshes) {
        const Material& material = scene.materials[std::size_t(mesh.material)];
        std::array<KindId, kLobeCount> lobes{};
        for (int k = 0; k < kLobeCount; ++k) {
            Vertex v = lobe_vertex(LobeKind(k), material);
            v.object_label = mesh.object_label;
            lobes[k] = intern(v);
        }
        m_scatter.push_back(lobes);
        // A light's L vertex carries its light label only; an emissive object's O vertex
        // carries its object and material labels like any surface.
        Vertex e;
        e.event = material.is_light ? EventType::Light : EventType::Object;
        e.object_label = mesh.object_label;
        if (!material.is_light) {
            e.material_label = material.label;
        }
        m_emission.push_back(intern(e));
    }
    for (const PunctualLight& light : scene.lights) {
        Vertex v;
        v.event = EventType::Light;
        v.object_label = light.label;
        v.delta_light = true;
        m_punctual.push_back(intern(v));
    }
    Vertex background;
    background.event = EventType::Background;
    m_background = intern(background);
}

}  // namespace lpe::render
