// The vertex kinds a scene can produce, interned before rendering so that threads only read:
// the camera, every (mesh, lobe) pair, every emitter. Render-time AOVs bind their DFAs to this
// table; the path log stores signatures of these ids.
#pragma once

#include "lpe/alphabet.h"
#include "render/bsdf.h"
#include "render/scene.h"

#include <array>
#include <vector>

namespace lpe::render {

class EventTable {
public:
    using KindId = VertexKindTable::KindId;

    explicit EventTable(const Scene& scene);

    KindId camera() const { return m_camera; }
    /// The kind of scattering off mesh `mesh` through `lobe`.
    KindId scatter(std::size_t mesh, LobeKind lobe) const { return m_scatter[mesh][int(lobe)]; }
    /// The kind of hitting the emission of mesh `mesh`: L for light materials, O otherwise.
    KindId emission(std::size_t mesh) const { return m_emission[mesh]; }
    KindId punctual(std::size_t light) const { return m_punctual[light]; }
    KindId background() const { return m_background; }

    const VertexKindTable& kinds() const { return m_kinds; }

private:
    KindId intern(const Vertex& v);
    VertexKindTable m_kinds;
    KindId m_camera = 0;
    KindId m_background = 0;
    std::vector<std::array<KindId, kLobeCount>> m_scatter;
    std::vector<KindId> m_emission;
    std::vector<KindId> m_punctual;
};

}  // namespace lpe::render
