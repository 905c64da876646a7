// The BSDF built from precomputed material constants, which skips the weights of lobes that
// lobe_can_scatter() rules out, against the reference constructor that computes every lobe:
// the same bits for every probability, value, density and sample, over materials at the edges
// of every factor (NaN included) and many angles.
#include "test_scenes.h"

#include "render/bsdf.h"
#include "render/rng.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

namespace lpe::render {
namespace {

std::uint32_t bits(float x) {
    std::uint32_t b = 0;
    std::memcpy(&b, &x, sizeof b);
    return b;
}

void expect_same(Rgb a, Rgb b, const char* what, int material) {
    EXPECT_EQ(bits(a.r), bits(b.r)) << what << ", material " << material;
    EXPECT_EQ(bits(a.g), bits(b.g)) << what << ", material " << material;
    EXPECT_EQ(bits(a.b), bits(b.b)) << what << ", material " << material;
}

TEST(BsdfConstantsTest, PrunedConstructorGivesTheReferenceBits) {
    const float levels[] = {0.0f, 1e-4f, 0.5f, 1.0f, std::numeric_limits<float>::quiet_NaN()};
    Rng rng(11, 0, 0);
    int present = 0, pruned = 0, flat = 0;
    for (int i = 0; i < 400; ++i) {
        // NaN rarely, so that most materials are ordinary ones.
        auto pick = [&] {
            return levels[std::min(rng.next() < 0.03f ? 4 : 3, int(rng.next() * 4))];
        };
        const Material m = testing::random_material(rng, pick);
        const AlbedoTables tables = AlbedoTables::compute(m);
        const BsdfConstants constants = BsdfConstants::compute(m, &tables);
        flat += constants.flat_albedo ? 1 : 0;
        for (int k = 0; k < kLobeCount; ++k) {
            (constants.present[k] ? present : pruned) += 1;
        }
        for (int j = 0; j < 8; ++j) {
            const float cos_o = j == 0 ? 0.0f : rng.next();
            const Vec3 wo{std::sqrt(1 - cos_o * cos_o), 0, cos_o};
            const bool entering = rng.next() < 0.5f;
            const SurfaceBsdf reference(m, tables, m.base_color, wo, entering);
            const SurfaceBsdf pruned_bsdf(m, tables, constants, m.base_color, wo, entering);
            const Vec3 wi =
                normalize(Vec3{rng.next() - 0.5f, rng.next() - 0.5f, rng.next() - 0.5f});
            const float u1 = rng.next(), u2 = rng.next();
            for (int k = 0; k < kLobeCount; ++k) {
                const auto lobe = LobeKind(k);
                EXPECT_EQ(bits(reference.lobe_probability(lobe)),
                          bits(pruned_bsdf.lobe_probability(lobe)))
                    << "lobe " << k << ", material " << i;
                EXPECT_EQ(reference.is_delta(lobe), pruned_bsdf.is_delta(lobe));
                expect_same(reference.eval(lobe, wi), pruned_bsdf.eval(lobe, wi), "eval", i);
                EXPECT_EQ(bits(reference.pdf(lobe, wi)), bits(pruned_bsdf.pdf(lobe, wi)))
                    << "pdf of lobe " << k << ", material " << i;
                const LobeSample a = reference.sample(lobe, u1, u2),
                                 b = pruned_bsdf.sample(lobe, u1, u2);
                EXPECT_EQ(bits(a.pdf), bits(b.pdf)) << "sample pdf, material " << i;
                expect_same(a.weight, b.weight, "sample weight", i);
                expect_same(Rgb(a.wi.x, a.wi.y, a.wi.z), Rgb(b.wi.x, b.wi.y, b.wi.z), "sample wi",
                            i);
            }
            LobeKind a = LobeKind::Diffuse, b = LobeKind::Diffuse;
            const float u = rng.next();
            EXPECT_EQ(reference.choose_lobe(u, a), pruned_bsdf.choose_lobe(u, b));
            EXPECT_EQ(a, b);
        }
    }
    EXPECT_GT(present, 500);
    EXPECT_GT(pruned, 500);  // the pruning has something to skip
    EXPECT_GT(flat, 5);      // and so do the skipped albedo lookups
}

// Which materials skip the albedo lookups: only those whose layers above the base scale
// nothing (the Lambertian and plain metal or glass ones), never without the tables.
TEST(BsdfConstantsTest, FlatAlbedoOnlyWhereNoLayerScales) {
    Material lambert = testing::diffuse(0.5f);
    const AlbedoTables lambert_tables = AlbedoTables::compute(lambert);
    EXPECT_TRUE(BsdfConstants::compute(lambert, &lambert_tables).flat_albedo);
    EXPECT_FALSE(BsdfConstants::compute(lambert).flat_albedo);
    Material plastic = lambert;
    plastic.specular = 1;  // a dielectric specular layer: its tables are not zero
    const AlbedoTables plastic_tables = AlbedoTables::compute(plastic);
    EXPECT_FALSE(BsdfConstants::compute(plastic, &plastic_tables).flat_albedo);
    Material coated = lambert;
    coated.clearcoat = 0.5f;
    const AlbedoTables coated_tables = AlbedoTables::compute(coated);
    EXPECT_FALSE(BsdfConstants::compute(coated, &coated_tables).flat_albedo);
    Material velvet = lambert;
    velvet.sheen_color = Rgb(0.2f);
    const AlbedoTables velvet_tables = AlbedoTables::compute(velvet);
    EXPECT_FALSE(BsdfConstants::compute(velvet, &velvet_tables).flat_albedo);
}

// A Lambertian material has one lobe, whose probability the pruned constructor sets without
// dividing: the same bits as w / total for every weight, infinite and NaN included.
TEST(BsdfConstantsTest, OneLobeProbabilityMatchesTheDivision) {
    const float inf = std::numeric_limits<float>::infinity();
    const float nan = std::numeric_limits<float>::quiet_NaN();
    int one_lobe = 0;
    for (float base : {0.5f, 1e-30f, 0.0f, -1.0f, inf, nan}) {
        Material m;
        m.base_color = Rgb(base);
        m.specular = 0;
        m.roughness = 1;
        const AlbedoTables tables = AlbedoTables::compute(m);
        const BsdfConstants constants = BsdfConstants::compute(m, &tables);
        if (constants.present_count != 1) {
            continue;  // black or negative: no lobe at all
        }
        ++one_lobe;
        const Vec3 wo = normalize(Vec3{0.3f, 0, 1});
        const SurfaceBsdf reference(m, tables, m.base_color, wo, true);
        const SurfaceBsdf pruned_bsdf(m, tables, constants, m.base_color, wo, true);
        EXPECT_EQ(bits(reference.lobe_probability(LobeKind::Diffuse)),
                  bits(pruned_bsdf.lobe_probability(LobeKind::Diffuse)))
            << "base colour " << base;
    }
    EXPECT_EQ(one_lobe, 4);
}

}  // namespace
}  // namespace lpe::render
