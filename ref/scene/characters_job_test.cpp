// ref/scene/characters_job_test.cpp: the multi-character form of the job (docs/job.md
// `characters`): parsing, its limits and errors, the written form, and the one-character view.
#include "ref/scene/job.h"

#include "ref/io/error.h"
#include "ref/scene/facs.h"
#include "ref/scene/limits.h"
#include "tests/support/test_temp_dir.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace ohref::ref {
namespace {

std::string parseError(const std::string& text) {
    try {
        parseJob(text, "dir/job.json");
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

void expectError(const std::string& text, const std::string& expected) {
    const std::string message = parseError(text);
    EXPECT_NE(message.find(expected), std::string::npos) << "job: " << text << "\nmessage: " << message << "\nexpected: " << expected;
}

constexpr const char* kTwo = R"({
  "characters": [
    { "scene": "a.glb", "pose": { "time": 0.5, "morphWeights": { "jawOpen": 0.4 } }, "morphOrder": "beforeSkinning" },
    { "transform": { "translation": [1, 0, -2], "rotation": [0, 0.70710678, 0, 0.70710678], "scale": 0.5 },
      "pose": { "clips": [], "morphWeights": { "eyeBlinkLeft": 1 } }, "lod": 2 }
  ]
})";

TEST(CharactersJob, ParsesEachCharactersKeys) {
    const Job job = parseJob(kTwo, "dir/job.json");
    ASSERT_EQ(job.characters.size(), 2u);
    const CharacterDesc& a = job.characters[0];
    const CharacterDesc& b = job.characters[1];
    EXPECT_EQ(a.scene, "dir/a.glb");  // relative to the job file, as the top-level scene
    EXPECT_EQ(a.pose.time, 0.5f);
    ASSERT_EQ(a.pose.morphWeights.size(), 1u);
    EXPECT_EQ(a.pose.morphWeights[0].facs, facsIndex("jawOpen"));
    EXPECT_EQ(a.morphOrder, MorphOrder::BeforeSkinning);
    EXPECT_TRUE(a.transform.identity());
    EXPECT_EQ(a.lod, 0);
    EXPECT_EQ(b.scene, "builtin:human");
    EXPECT_EQ(b.transform.translation, glm::vec3(1, 0, -2));
    EXPECT_FLOAT_EQ(b.transform.rotation.y, 0.70710678f);
    EXPECT_FLOAT_EQ(b.transform.rotation.w, 0.70710678f);
    EXPECT_EQ(b.transform.scale, 0.5f);
    EXPECT_TRUE(b.pose.clipsGiven);
    EXPECT_EQ(b.pose.morphWeights[0].facs, facsIndex("eyeBlinkLeft"));
    EXPECT_EQ(b.morphOrder, MorphOrder::AfterSkinning);
    EXPECT_EQ(b.lod, 2);
}

TEST(CharactersJob, OneCharacterViewOfEachForm) {
    const Job two = parseJob(kTwo, "dir/job.json");
    const Job second = characterJob(two, 1);
    EXPECT_TRUE(second.characters.empty());
    EXPECT_EQ(second.scene, "builtin:human");
    EXPECT_EQ(second.lod, 2);
    EXPECT_EQ(second.pose.morphWeights[0].facs, facsIndex("eyeBlinkLeft"));
    EXPECT_EQ(characterPointer(two, 1, "transform/rotation"), "/characters/1/transform/rotation");

    const Job one = parseJob(R"({"scene": "b.glb", "lod": 1, "pose": {"time": 2}})", "dir/job.json");
    const std::vector<CharacterDesc> chars = jobCharacters(one);
    ASSERT_EQ(chars.size(), 1u);
    EXPECT_EQ(chars[0].scene, "dir/b.glb");
    EXPECT_EQ(chars[0].lod, 1);
    EXPECT_EQ(chars[0].pose.time, 2.0f);
    EXPECT_TRUE(chars[0].transform.identity());
    EXPECT_EQ(characterPointer(one, 0, "scene"), "/scene");
}

TEST(CharactersJob, TransformMatrixIsTranslationRotationScale) {
    CharacterTransform t;
    t.translation = {1, 2, 3};
    t.rotation = glm::quat(0.70710678f, 0, 0.70710678f, 0);  // 90 degrees about +y
    t.scale = 2;
    const glm::vec4 p = t.matrix() * glm::vec4(1, 0, 0, 1);  // +x turns to -z, doubled, then moved
    EXPECT_NEAR(p.x, 1.0f, 1e-6f);
    EXPECT_NEAR(p.y, 2.0f, 1e-6f);
    EXPECT_NEAR(p.z, 1.0f, 1e-6f);
    EXPECT_FALSE(t.identity());
    EXPECT_TRUE(CharacterTransform{}.identity());
    EXPECT_EQ(CharacterTransform{}.matrix(), glm::mat4(1.0f));
}

TEST(CharactersJob, TheTwoFormsAreExclusive) {
    expectError(R"({"scene": "builtin:human", "characters": [{}]})", "dir/job.json: /characters: cannot be combined with /scene");
    expectError(R"({"pose": {"time": 1}, "characters": [{}]})", "/characters: cannot be combined with /pose");
    expectError(R"({"morphOrder": "beforeSkinning", "characters": [{}]})", "/characters: cannot be combined with /morphOrder");
    expectError(R"({"lod": 1, "characters": [{}]})", "/characters: cannot be combined with /lod");
}

TEST(CharactersJob, BadCharactersNameTheirPointer) {
    expectError(R"({"characters": []})", "/characters: expected at least one character");
    expectError(R"({"characters": {}})", "/characters: expected an array of characters");
    expectError(R"({"characters": [{}, {"colour": 1}]})", "/characters/1");
    expectError(R"({"characters": [{}, {"transform": {"rotation": [0, 0, 0, 0.9]}}]})",
                "dir/job.json: /characters/1/transform/rotation: [0,0,0,0.9] is not a unit quaternion");
    expectError(R"({"characters": [{"transform": {"rotation": [0, 0, 1]}}]})", "/characters/0/transform/rotation: expected a quaternion");
    expectError(R"({"characters": [{"transform": {"scale": 0}}]})", "/characters/0/transform/scale");
    expectError(R"({"characters": [{"transform": {"scale": -1}}]})", "/characters/0/transform/scale");
    expectError(R"({"characters": [{"transform": {"translation": [0, 1e39, 0]}}]})", "/characters/0/transform/translation/1");
    expectError(R"({"characters": [{"transform": {"shear": 1}}]})", "/characters/0/transform");
    expectError(R"({"characters": [{"lod": -1}]})", "/characters/0/lod");
    expectError(R"({"characters": [{"pose": {"morphWeights": {"jawOpen": 2}}}]})", "/characters/0/pose/morphWeights/jawOpen");
    expectError(R"({"characters": [{"scene": "builtin:robot"}]})", "/characters/0/scene");
    // Within 1e-3 of unit length is accepted.
    EXPECT_EQ(parseError(R"({"characters": [{"transform": {"rotation": [0, 0, 0, 1.0009]}}]})"), "");
}

TEST(CharactersJob, CountIsLimited) {
    std::string text = R"({"characters": [)";
    for (int i = 0; i <= kMaxCharacters; ++i) text += (i ? ", {}" : "{}");
    text += "]}";
    expectError(text, "/characters: " + std::to_string(kMaxCharacters + 1) + " characters is more than the limit, " +
                          std::to_string(kMaxCharacters));
}

TEST(CharactersJob, WrittenFormRoundTrips) {
    // A job file in the working folder: the written scene paths read back as themselves.
    const Job job = parseJob(kTwo, "job.json");
    const std::string text = jobToJson(job);
    EXPECT_EQ(text.rfind("{\n  \"scene\"", 0), std::string::npos) << "no top-level scene: " << text;
    const Job back = parseJob(text, "job.json");
    EXPECT_EQ(jobToJson(back), text);
    ASSERT_EQ(back.characters.size(), 2u);
    for (std::size_t i = 0; i < 2; ++i) {
        const CharacterDesc &a = job.characters[i], &b = back.characters[i];
        EXPECT_EQ(a.scene, b.scene);
        EXPECT_EQ(a.transform.translation, b.transform.translation);
        EXPECT_EQ(a.transform.rotation, b.transform.rotation);
        EXPECT_EQ(a.transform.scale, b.transform.scale);
        EXPECT_EQ(a.pose.morphWeights, b.pose.morphWeights);
        EXPECT_EQ(a.pose.time, b.pose.time);
        EXPECT_EQ(a.pose.clipsGiven, b.pose.clipsGiven);
        EXPECT_EQ(a.morphOrder, b.morphOrder);
        EXPECT_EQ(a.lod, b.lod);
    }
}

TEST(CharactersJob, CheckJobFilesNamesTheCharacter) {
    const testing::TempDir dir;
    const std::string path = dir.file("job.json");
    Job job = parseJob(R"({"characters": [{}, {"scene": "missing.glb"}]})", path);
    try {
        checkJobFiles(job);
        FAIL() << "a missing scene was accepted";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find(path + ": /characters/1/scene: "), std::string::npos) << e.what();
    }
}

}  // namespace
}  // namespace ohref::ref

namespace ohref::ref {
namespace {

// A character's optional name: kept, written out, found by characterIndex beside its index;
// unique, not empty, not all digits (the index is the key already).
TEST(CharactersJob, NamesAreUniqueAndFindTheCharacter) {
    const Job job = parseJob(R"({"characters": [{"name": "alice"}, {}]})", "dir/job.json");
    EXPECT_EQ(job.characters[0].name, "alice");
    EXPECT_EQ(job.characters[1].name, "");
    EXPECT_EQ(characterIndex(job, "alice", "--character"), 0u);
    EXPECT_EQ(characterIndex(job, "0", "--character"), 0u);
    EXPECT_EQ(characterIndex(job, "1", "--character"), 1u);
    EXPECT_EQ(characterKeys(job), "0 or alice, 1");
    try {
        characterIndex(job, "bob", "--character");
        ADD_FAILURE() << "bob names no character";
    } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()), "--character bob: names no character of dir/job.json (expected 0 or alice, 1)");
    }
    EXPECT_EQ(parseJob(jobToJson(job), "dir/job.json").characters[0].name, "alice");
    EXPECT_EQ(jobToJson(job).find("\"name\": \"\""), std::string::npos) << "no name is not written";
    expectError(R"({"characters": [{"name": "a"}, {"name": "a"}]})", "/characters/1/name: \"a\" is also the name of /characters/0");
    expectError(R"({"characters": [{"name": "12"}]})", "/characters/0/name: \"12\" is all digits");
    expectError(R"({"characters": [{"name": ""}]})", "/characters/0/name");

    Job timed = job;
    setPoseTime(timed, 1.5f);
    EXPECT_EQ(timed.characters[0].pose.time, 1.5f);
    EXPECT_EQ(timed.characters[1].pose.time, 1.5f);
}

}  // namespace
}  // namespace ohref::ref
