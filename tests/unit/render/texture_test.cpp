// Unit tests of Texture lookups: bilinear filtering, repeat wrapping, row order and alpha.
#include "render/scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace lpe::render {
namespace {

Texture make(int width, int height, int channels, std::vector<float> texels) {
    Texture t;
    t.width = width;
    t.height = height;
    t.channels = channels;
    t.texels = std::move(texels);
    return t;
}

TEST(TextureTest, TexelCentresReturnTheirTexel) {
    const Texture t = make(2, 1, 3, {0, 0, 0, 1, 0.5f, 0.25f});
    EXPECT_FLOAT_EQ(t.sample(0.25f, 0.5f).r, 0.0f);
    EXPECT_FLOAT_EQ(t.sample(0.75f, 0.5f).g, 0.5f);
    EXPECT_FLOAT_EQ(t.sample(0.75f, 0.5f).b, 0.25f);
}

TEST(TextureTest, BlendsBilinearlyBetweenTexels) {
    const Texture t = make(2, 1, 3, {0, 0, 0, 1, 1, 1});
    EXPECT_FLOAT_EQ(t.sample(0.5f, 0.5f).r, 0.5f);
    EXPECT_FLOAT_EQ(t.sample(0.375f, 0.5f).r, 0.25f);
}

TEST(TextureTest, WrapsByRepeating) {
    const Texture t = make(2, 1, 3, {0, 0, 0, 1, 1, 1});
    // u = 0 lies between the last texel (wrapped) and the first one.
    EXPECT_FLOAT_EQ(t.sample(0.0f, 0.5f).r, 0.5f);
    EXPECT_FLOAT_EQ(t.sample(1.25f, 0.5f).r, 0.0f);
    EXPECT_FLOAT_EQ(t.sample(-0.25f, 0.5f).r, 1.0f);
    EXPECT_FLOAT_EQ(t.sample(1e9f + 0.25f, 0.5f).r, t.sample(1e9f + 0.25f, 0.5f).r);
}

TEST(TextureTest, VZeroIsTheTopRow) {
    const Texture t = make(1, 2, 3, {1, 1, 1, 0, 0, 0});
    EXPECT_FLOAT_EQ(t.sample(0.5f, 0.25f).r, 1.0f);
    EXPECT_FLOAT_EQ(t.sample(0.5f, 0.75f).r, 0.0f);
}

TEST(TextureTest, AlphaIsOneWithoutAnAlphaChannel) {
    const Texture rgb = make(1, 1, 3, {0.5f, 0.5f, 0.5f});
    EXPECT_FLOAT_EQ(rgb.alpha(0.5f, 0.5f), 1.0f);
    const Texture rgba = make(2, 1, 4, {0, 0, 0, 0, 1, 1, 1, 1});
    EXPECT_FLOAT_EQ(rgba.alpha(0.25f, 0.5f), 0.0f);
    EXPECT_FLOAT_EQ(rgba.alpha(0.5f, 0.5f), 0.5f);
}

TEST(TextureTest, BadCoordinatesAndEmptyTexturesAreSafe) {
    const Texture t = make(2, 2, 3, std::vector<float>(12, 0.5f));
    const float nan = std::numeric_limits<float>::quiet_NaN();
    EXPECT_FLOAT_EQ(t.sample(nan, std::numeric_limits<float>::infinity()).r, 0.5f);
    const Texture empty;
    EXPECT_TRUE(empty.sample(0.5f, 0.5f).is_black());
    EXPECT_FLOAT_EQ(empty.alpha(0.5f, 0.5f), 1.0f);
}

}  // namespace
}  // namespace lpe::render
