// Everything a ray hit needs from its triangle, gathered into one record per triangle before
// rendering: the corners, the unit geometric normal and the vertex normals and uvs. A hit then
// reads one record (two cache lines) instead of the mesh's index, position, normal and uv
// arrays, and the geometric normal is normalised once per triangle instead of once per hit.
#pragma once

#include "render/scene.h"

#include <cstddef>
#include <vector>

namespace lpe::render {

/// One triangle in world space.
struct ShadingTriangle {
    Vec3 p0, p1, p2;   ///< the corners, in index order
    Vec3 ng;           ///< normalize(cross(p1 - p0, p2 - p0)): the front (counter-clockwise) side
    Vec3 n0, n1, n2;   ///< vertex normals; zero when the mesh has none
    float uv[6] = {};  ///< (u, v) of each corner; zero when the mesh has none
};

/// The ShadingTriangle of every triangle of a scene, by (mesh, triangle). Immutable once built
/// and shared by all threads.
class ShadingTriangles {
public:
    explicit ShadingTriangles(const Scene& scene);

    const ShadingTriangle& get(std::size_t mesh, std::size_t triangle) const {
        return m_triangles[m_first[mesh] + triangle];
    }
    bool has_normals(std::size_t mesh) const { return m_has_normals[mesh] != 0; }
    bool has_uvs(std::size_t mesh) const { return m_has_uvs[mesh] != 0; }

private:
    std::vector<ShadingTriangle> m_triangles;
    std::vector<std::size_t> m_first;  ///< index of each mesh's first triangle
    std::vector<char> m_has_normals;
    std::vector<char> m_has_uvs;
};

}  // namespace lpe::render
