// Tests of the event alphabet: letters, label strings of a vertex, kind interning, well-formedness.
#include "lpe/alphabet.h"

#include <gtest/gtest.h>

namespace lpe {
namespace {

TEST(AlphabetTest, LettersRoundTrip) {
    for (int e = 0; e < kEventTypeCount; ++e) {
        EXPECT_EQ(event_from_letter(event_letter(EventType(e))), EventType(e));
    }
    for (int s = 1; s < kScatterCount; ++s) {
        EXPECT_EQ(scatter_from_letter(scatter_letter(Scatter(s))), Scatter(s));
    }
    EXPECT_FALSE(event_from_letter('E'));
    EXPECT_FALSE(scatter_from_letter('d'));
}

TEST(AlphabetTest, LabelStringsUseTheMaterialPrefix) {
    Vertex v{EventType::Reflection, Scatter::Glossy, "cube", "1", Lobe::Coat, false};
    EXPECT_TRUE(v.has_label("cube"));
    EXPECT_TRUE(v.has_label("m1"));
    EXPECT_TRUE(v.has_label("mcoat"));
    EXPECT_FALSE(v.has_label("1"));
    EXPECT_FALSE(v.has_label("msheen"));
    EXPECT_FALSE(v.has_label("mcube"));
    EXPECT_FALSE(v.has_label(""));
    EXPECT_FALSE(v.has_label("m"));
    EXPECT_EQ(v.label_count(), 3);
    // An object labelled "m1" and a material labelled "1" both carry the string "m1".
    Vertex object_m1{EventType::Reflection, Scatter::Diffuse, "m1", "", Lobe::None, false};
    EXPECT_TRUE(object_m1.has_label("m1"));
    Vertex unlabelled{EventType::Reflection, Scatter::Diffuse, "", "", Lobe::None, false};
    EXPECT_FALSE(unlabelled.has_label("m"));
    EXPECT_EQ(unlabelled.label_count(), 0);
}

TEST(AlphabetTest, KindsAreInternedInFirstSeenOrder) {
    VertexKindTable table;
    Vertex a{EventType::Camera, Scatter::None, "", "", Lobe::None, false};
    Vertex b{EventType::Reflection, Scatter::Diffuse, "floor", "", Lobe::None, false};
    Vertex c{EventType::Reflection, Scatter::Diffuse, "", "floor", Lobe::None, false};
    EXPECT_EQ(table.intern(a), 0);
    EXPECT_EQ(table.intern(b), 1);
    EXPECT_EQ(table.intern(c), 2);  // the same string in another field is another kind
    EXPECT_EQ(table.intern(b), 1);
    EXPECT_EQ(table.find(c), 2);
    EXPECT_EQ(table.size(), 3u);
    Vertex delta{EventType::Light, Scatter::None, "key", "", Lobe::None, true};
    Vertex area = delta;
    area.delta_light = false;
    EXPECT_NE(table.intern(delta), table.intern(area));
}

TEST(AlphabetTest, WellFormedPaths) {
    Vertex c;
    c.event = EventType::Camera;
    Vertex r;
    r.event = EventType::Reflection;
    r.scatter = Scatter::Diffuse;
    Vertex l;
    l.event = EventType::Light;
    Vertex b;
    b.event = EventType::Background;
    EXPECT_TRUE(is_well_formed({c, l}));
    EXPECT_TRUE(is_well_formed({c, r, r, b}));
    EXPECT_FALSE(is_well_formed({c}));
    EXPECT_FALSE(is_well_formed({r, l}));
    EXPECT_FALSE(is_well_formed({c, r}));
    EXPECT_FALSE(is_well_formed({c, l, r, l}));
    EXPECT_FALSE(is_well_formed({c, c, l}));
}

}  // namespace
}  // namespace lpe
