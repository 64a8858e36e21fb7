#include "ref/scene/facs.h"

#include <gtest/gtest.h>

namespace ohref::ref {
namespace {

// docs/pipeline.md §2: the 52 ARKit names in alphabetical order map to their own index.
TEST(Facs, CanonicalNamesMapToTheirIndex) {
    for (int i = 0; i < kFacsCount; ++i) EXPECT_EQ(facsIndex(kFacsNames[i]), i) << kFacsNames[i];
    EXPECT_EQ(kFacsNames[8], "eyeBlinkLeft");
    EXPECT_EQ(kFacsNames[24], "jawOpen");
    EXPECT_EQ(kFacsNames[51], "tongueOut");
}

// docs/scene.md: case, separators, short side suffixes and namespace prefixes are accepted.
TEST(Facs, CommonVariantsAreMatched) {
    EXPECT_EQ(facsIndex("eyeBlink_L"), 8);
    EXPECT_EQ(facsIndex("eyeBlink_R"), 9);
    EXPECT_EQ(facsIndex("EyeBlinkLeft"), 8);
    EXPECT_EQ(facsIndex("eye_blink_left"), 8);
    EXPECT_EQ(facsIndex("eyeBlinkL"), 8);
    EXPECT_EQ(facsIndex("blendShape1.jawOpen"), 24);
    EXPECT_EQ(facsIndex("JAWOPEN"), 24);
    EXPECT_EQ(facsIndex("mouthSmile_L"), 43);
    EXPECT_EQ(facsIndex("bs_mouthSmile_R"), 44);
}

// Names that end in l or r by themselves are not mistaken for a side.
TEST(Facs, SideSuffixDoesNotCaptureFunnelOrPucker) {
    EXPECT_EQ(facsIndex("mouthFunnel"), 31);
    EXPECT_EQ(facsIndex("mouthPucker"), 37);
    EXPECT_EQ(facsIndex("mouthRollUpper"), 40);
}

TEST(Facs, UnknownNamesAreRejected) {
    EXPECT_EQ(facsIndex("thin"), -1);
    EXPECT_EQ(facsIndex("angle"), -1);
    EXPECT_EQ(facsIndex(""), -1);
    EXPECT_EQ(facsIndex("eyeBlink"), -1);
}

}  // namespace
}  // namespace ohref::ref
