// Tests of the renderer's small math: normals under rotations and non-uniform scales.
#include "render/math.h"

#include <gtest/gtest.h>

namespace lpe::render {
namespace {

Transform rotation_y(float angle) {
    Transform t;
    t.m[0][0] = std::cos(angle), t.m[0][2] = std::sin(angle);
    t.m[2][0] = -std::sin(angle), t.m[2][2] = std::cos(angle);
    return t;
}

void expect_near(Vec3 a, Vec3 b) {
    EXPECT_NEAR(a.x, b.x, 1e-5f);
    EXPECT_NEAR(a.y, b.y, 1e-5f);
    EXPECT_NEAR(a.z, b.z, 1e-5f);
}

TEST(MathTest, NormalsRotateWithTheSurface) {
    // A rotation turns normals exactly as it turns vectors (glTF nodes rotate mirrors and lights).
    for (float angle : {0.3f, 0.785398f, 2.0f}) {
        const Transform r = rotation_y(angle);
        const Vec3 n = normalize(Vec3{0.2f, 0.5f, 0.8f});
        expect_near(r.normal(n), normalize(r.vector(n)));
    }
}

TEST(MathTest, NormalsStayPerpendicularUnderNonUniformScale) {
    Transform t = rotation_y(0.4f);
    Transform scale;
    scale.m[0][0] = 3.0f;
    scale.m[1][1] = 0.5f;
    t = t * scale;
    const Vec3 tangent = normalize(Vec3{1, 1, 0});
    const Vec3 n = normalize(Vec3{1, -1, 0.3f} - tangent * dot(Vec3{1, -1, 0.3f}, tangent));
    ASSERT_NEAR(dot(n, tangent), 0.0f, 1e-6f);
    EXPECT_NEAR(dot(t.normal(n), normalize(t.vector(tangent))), 0.0f, 1e-5f);
    // A mirroring transform mirrors the normal too (the loader reverses the winding to match).
    Transform mirror;
    mirror.m[0][0] = -1;
    expect_near(mirror.normal(Vec3{1, 0, 0}), Vec3{-1, 0, 0});
}

}  // namespace
}  // namespace lpe::render
