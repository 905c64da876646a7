// Transform composition and normal transformation.
#include "render/math.h"

namespace lpe::render {

Vec3 Transform::normal(Vec3 n) const {
    // The inverse transpose of the 3x3 part is its cofactor matrix over the determinant. Only
    // the determinant's sign matters for a direction that is normalised afterwards.
    const float a = m[0][0], b = m[0][1], c = m[0][2];
    const float d = m[1][0], e = m[1][1], f = m[1][2];
    const float g = m[2][0], h = m[2][1], i = m[2][2];
    const float c00 = e * i - f * h, c01 = f * g - d * i, c02 = d * h - e * g;
    const float c10 = c * h - b * i, c11 = a * i - c * g, c12 = b * g - a * h;
    const float c20 = b * f - c * e, c21 = c * d - a * f, c22 = a * e - b * d;
    const float det = a * c00 + b * c01 + c * c02;
    const float s = det < 0 ? -1.0f : 1.0f;
    // n' = cofactor(M) n / det: row i of the cofactor matrix gives component i.
    return normalize(Vec3{c00 * n.x + c01 * n.y + c02 * n.z, c10 * n.x + c11 * n.y + c12 * n.z,
                          c20 * n.x + c21 * n.y + c22 * n.z}
                     * s);
}

Transform operator*(const Transform& a, const Transform& b) {
    Transform r;
    for (int i = 0; i < 4; ++i) {
        for (int j = 0; j < 4; ++j) {
            float sum = 0;
            for (int k = 0; k < 4; ++k) {
                sum += a.m[i][k] * b.m[k][j];
            }
            r.m[i][j] = sum;
        }
    }
    return r;
}

}  // namespace lpe::render
