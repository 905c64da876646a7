// Gathering each triangle's corners, normals and uvs into one record.
#include "render/shading_triangles.h"

namespace lpe::render {

ShadingTriangles::ShadingTriangles(const Scene& scene) {
    std::size_t total = 0;
    for (const Mesh& mesh : scene.meshes) {
        m_first.push_back(total);
        m_has_normals.push_back(mesh.normals.empty() ? 0 : 1);
        m_has_uvs.push_back(mesh.uvs.empty() ? 0 : 1);
        total += mesh.indices.size() / 3;
    }
    m_triangles.reserve(total);
    for (const Mesh& mesh : scene.meshes) {
        for (std::size_t t = 0; t < mesh.indices.size() / 3; ++t) {
            const std::uint32_t i[3] = {mesh.indices[3 * t], mesh.indices[3 * t + 1],
                                        mesh.indices[3 * t + 2]};
            ShadingTriangle s;
            s.p0 = mesh.positions[i[0]];
            s.p1 = mesh.positions[i[1]];
            s.p2 = mesh.positions[i[2]];
            // The same expression the hit evaluated before, so the normal keeps its bits.
            s.ng = normalize(cross(s.p1 - s.p0, s.p2 - s.p0));
            if (!mesh.normals.empty()) {
                s.n0 = mesh.normals[i[0]];
                s.n1 = mesh.normals[i[1]];
                s.n2 = mesh.normals[i[2]];
            }
            if (!mesh.uvs.empty()) {
                for (int k = 0; k < 3; ++k) {
                    s.uv[2 * k] = mesh.uvs[2 * i[k]];
                    s.uv[2 * k + 1] = mesh.uvs[2 * i[k] + 1];
                }
            }
            m_triangles.push_back(s);
        }
    }
}

}  // namespace lpe::render
