#include "ref/frame/profile.h"

#include "raster/setup.h"
#include "ref/io/error.h"
#include "ref/scene/job.h"
#include "tests/support/input_error.h"
#include "tests/support/test_temp_dir.h"

#include <gtest/gtest.h>

#include <fstream>
#include <string>

namespace ohref::ref {
namespace {

template <class F>
std::string errorOf(F&& f) {
    return testutil::inputErrorOf(std::forward<F>(f));
}

TEST(Profile, ReferenceIsTheDefaultFrame) {
    const Profile p = loadProfile("reference");
    EXPECT_TRUE(p.isReference());
    EXPECT_TRUE(loadProfile("").isReference());
    EXPECT_EQ(p.halfStore, raster::HalfStore{});
    EXPECT_EQ(p.subPixelBits, 8);
    ASSERT_FALSE(builtinProfileNames().empty());
    EXPECT_EQ(builtinProfileNames().front(), "reference");
}

TEST(Profile, BuiltinProfilesParseAndRoundTrip) {
    for (const std::string& name : builtinProfileNames()) {
        const Profile p = loadProfile(name);
        EXPECT_EQ(p.name, name);
        const Profile back = parseProfile(profileToJson(p), "round trip");
        EXPECT_EQ(back.name, p.name);
        EXPECT_EQ(back.halfStore, p.halfStore) << name;
        EXPECT_EQ(back.subPixelBits, p.subPixelBits) << name;
        EXPECT_EQ(back.recorded, p.recorded) << name;
        EXPECT_EQ(back.implementation, p.implementation) << name;
    }
}

TEST(Profile, ParsesEveryEmulatedField) {
    const Profile p = parseProfile(R"({"profile": "x", "emulated": {"fp16Store": {"rounding": "nearestEven",
        "overflow": "nan", "infinity": "saturate", "subnormals": "flushed"}, "subPixelBits": 4}})", "x.json");
    EXPECT_EQ(p.halfStore.rounding, raster::HalfRounding::NearestEven);
    EXPECT_EQ(p.halfStore.overflow, raster::HalfOverflow::NaN);
    EXPECT_EQ(p.halfStore.infinity, raster::HalfOverflow::Saturate);
    EXPECT_TRUE(p.halfStore.flushSubnormals);
    EXPECT_EQ(p.subPixelBits, 4);
    EXPECT_FALSE(p.isReference());
}

TEST(Profile, BadFilesNameTheFieldAndTheProblem) {
    EXPECT_EQ(errorOf([] { parseProfile(R"({"emulated": {}})", "p.json"); }),
              "p.json: missing required key \"profile\" (the profile's name)");
    EXPECT_EQ(errorOf([] { parseProfile(R"({"profile": "p", "emulated": {"subPixelBits": 12}})", "p.json"); }),
              "p.json: /emulated/subPixelBits: 12 is out of range [4, 8]");
    EXPECT_EQ(errorOf([] { parseProfile(R"({"profile": "p", "emulated": {"fp16Store": {"rounding": "up"}}})", "p.json"); }),
              "p.json: /emulated/fp16Store/rounding: expected one of \"towardZero\", \"nearestEven\", got \"up\"");
    EXPECT_NE(errorOf([] { parseProfile(R"({"profile": "p", "emulated": {"lod": 1}})", "p.json"); }).find("/emulated/lod: unknown key"),
              std::string::npos);
    const std::string unknown = errorOf([] { loadProfile("radeon"); });
    EXPECT_NE(unknown.find("unknown profile \"radeon\" (the built-in profiles are \"reference\""), std::string::npos) << unknown;
    EXPECT_NE(errorOf([] { loadProfile("/nonexistent/p.json"); }).find("/nonexistent/p.json: cannot read"), std::string::npos);
}

TEST(Profile, ScopeAppliesAndRestores) {
    ASSERT_EQ(raster::halfStore(), raster::HalfStore{});
    ASSERT_EQ(raster::subPixelBits(), 8);
    Profile p;
    p.halfStore.rounding = raster::HalfRounding::NearestEven;
    p.subPixelBits = 4;
    {
        const ProfileScope scope(p);
        EXPECT_EQ(raster::halfStore().rounding, raster::HalfRounding::NearestEven);
        EXPECT_EQ(raster::subPixelBits(), 4);
        EXPECT_EQ(raster::Half::fromFloat(0.7269474f).bits, 0x39D1);
    }
    EXPECT_EQ(raster::halfStore(), raster::HalfStore{});
    EXPECT_EQ(raster::subPixelBits(), 8);
    EXPECT_EQ(raster::Half::fromFloat(0.7269474f).bits, 0x39D0);
}

TEST(Profile, JobKeyNamesABuiltinOrAFile) {
    const testing::TempDir temp("ohref-profile");
    const std::string dir = temp.path().string();
    {
        std::ofstream(dir + "/mine.json") << R"({"profile": "mine", "emulated": {"subPixelBits": 6}})";
    }
    const Job builtin = parseJob(R"({"profile": "reference"})", dir + "/job.json");
    EXPECT_EQ(builtin.profile, "reference");
    EXPECT_TRUE(jobProfile(builtin).isReference());
    const Job file = parseJob(R"({"profile": "mine.json"})", dir + "/job.json");
    EXPECT_EQ(file.profile, dir + "/mine.json");
    EXPECT_EQ(jobProfile(file).subPixelBits, 6);
    const Job bad = parseJob(R"({"profile": "radeon"})", dir + "/job.json");
    EXPECT_NE(errorOf([&] { jobProfile(bad); }).find(dir + "/job.json: /profile: unknown profile \"radeon\""), std::string::npos);
    // A job without the key writes none (jobs and references from before profiles are unchanged).
    EXPECT_EQ(jobToJson(defaultJob()).find("profile"), std::string::npos);
    EXPECT_NE(jobToJson(builtin).find("\"profile\": \"reference\""), std::string::npos);
}

}  // namespace
}  // namespace ohref::ref
