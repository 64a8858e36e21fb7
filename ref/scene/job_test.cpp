#include "ref/scene/job.h"
#include "tests/support/test_temp_dir.h"

#include "ref/io/atomic_file.h"
#include "ref/io/error.h"
#include "ref/scene/facs.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <sys/stat.h>
#include <unistd.h>

namespace ohref::ref {
namespace {

// The message of the InputError that parsing `text` as "job.json" throws, or "" if none.
std::string parseError(const std::string& text, const std::string& path = "job.json") {
    try {
        parseJob(text, path);
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

// Expects `text` to be rejected with a message containing `expected`.
void expectError(const std::string& text, const std::string& expected) {
    const std::string message = parseError(text);
    EXPECT_NE(message.find(expected), std::string::npos)
        << "job: " << text << "\nmessage: \"" << message << "\"\nexpected to contain: \"" << expected << '"';
}

// A fresh folder under the system temporary directory, removed at the end of the test.
using testing::TempDir;

void expectLightsEqual(const LightDesc& a, const LightDesc& b, const std::string& which) {
    EXPECT_EQ(a.direction, b.direction) << which;
    EXPECT_EQ(a.color, b.color) << which;
    EXPECT_EQ(a.intensity, b.intensity) << which;
}

// Field-by-field equality, naming the field that differs.
void expectJobsEqual(const Job& a, const Job& b) {
    EXPECT_EQ(a.scene, b.scene);
    EXPECT_EQ(a.environment, b.environment);
    EXPECT_EQ(a.camera.position, b.camera.position);
    EXPECT_EQ(a.camera.target, b.camera.target);
    EXPECT_EQ(a.camera.up, b.camera.up);
    EXPECT_EQ(a.camera.fovYDegrees, b.camera.fovYDegrees);
    EXPECT_EQ(a.camera.near, b.camera.near);
    EXPECT_EQ(a.camera.far, b.camera.far);
    EXPECT_EQ(a.width, b.width);
    EXPECT_EQ(a.height, b.height);
    EXPECT_EQ(a.quality, b.quality);
    expectLightsEqual(a.lighting.key, b.lighting.key, "key");
    expectLightsEqual(a.lighting.fill, b.lighting.fill, "fill");
    expectLightsEqual(a.lighting.rim, b.lighting.rim, "rim");
    EXPECT_EQ(a.sss.strength, b.sss.strength);
    EXPECT_EQ(a.sss.widthMetres, b.sss.widthMetres);
    EXPECT_EQ(a.bloom.threshold, b.bloom.threshold);
    EXPECT_EQ(a.bloom.intensity, b.bloom.intensity);
    EXPECT_EQ(a.bloom.radius, b.bloom.radius);
    EXPECT_EQ(a.dof.enabled, b.dof.enabled);
    EXPECT_EQ(a.dof.focalDistance, b.dof.focalDistance);
    EXPECT_EQ(a.dof.focalRange, b.dof.focalRange);
    EXPECT_EQ(a.dof.maxBlur, b.dof.maxBlur);
    EXPECT_EQ(a.pose.time, b.pose.time);
    EXPECT_EQ(a.pose.clipsGiven, b.pose.clipsGiven);
    ASSERT_EQ(a.pose.clips.size(), b.pose.clips.size());
    for (size_t i = 0; i < a.pose.clips.size(); ++i) {
        EXPECT_EQ(a.pose.clips[i].name, b.pose.clips[i].name) << "clip " << i;
        EXPECT_EQ(a.pose.clips[i].weight, b.pose.clips[i].weight) << "clip " << i;
        EXPECT_EQ(a.pose.clips[i].speed, b.pose.clips[i].speed) << "clip " << i;
        EXPECT_EQ(a.pose.clips[i].offset, b.pose.clips[i].offset) << "clip " << i;
        EXPECT_EQ(a.pose.clips[i].loop, b.pose.clips[i].loop) << "clip " << i;
    }
    EXPECT_EQ(a.pose.morphWeights, b.pose.morphWeights);
    EXPECT_EQ(a.pose.file, b.pose.file);
    EXPECT_EQ(a.morphOrder, b.morphOrder);
    EXPECT_EQ(a.textures, b.textures);
    EXPECT_EQ(a.skinning.normalizeWeights, b.skinning.normalizeWeights);
    EXPECT_EQ(a.background, b.background);
}

// The complete example of docs/job.md (keep the two in step).
const char* const kFullExample = R"({
  "scene": "characters/head.glb",
  "environment": "env/studio.hdr",
  "camera": {
    "position": [0.1, 1.6, 0.9],
    "target": [0.0, 1.5, 0.0],
    "up": [0, 1, 0],
    "fovY": 25,
    "near": 0.1,
    "far": 10
  },
  "output": { "width": 1280, "height": 720, "supersample": 2 },
  "quality": "medium",
  "lighting": {
    "key": { "direction": [-1, -0.8, -1], "color": "#FFF0E0", "intensity": 1.5 },
    "fill": { "direction": [1, -0.5, -1], "color": "#e6f0ff", "intensity": 0.3 },
    "rim": { "direction": [0, 0.2, 1], "color": "#ffffff", "intensity": 0.8 }
  },
  "sss": { "strength": 0.5, "width": 0.01 },
  "bloom": { "threshold": 1.0, "intensity": 0.2, "radius": 0.5 },
  "dof": { "enabled": true, "focalDistance": 0.9, "focalRange": 0.2, "maxBlur": 6 },
  "pose": {
    "time": 1.25,
    "clips": [
      { "name": "idle", "weight": 0.7 },
      { "name": "#1", "weight": 0.3, "speed": 2, "offset": 0.5, "loop": false }
    ],
    "morphWeights": { "jawOpen": 0.4, "eyeBlinkLeft": 1, "mouthSmile_R": 0.25 }
  },
  "morphOrder": "beforeSkinning",
  "skinning": { "normalizeWeights": false },
  "textures": "ktx2",
  "background": [0.1, 0.2, 0.3, 1]
}
)";

// docs/pipeline.md §3: lights, SSS, bloom, DoF and quality are the engine's values.
TEST(JobDefaults, MatchPipelineTable) {
    const Job job = defaultJob();
    EXPECT_EQ(job.path, "builtin:default");
    EXPECT_EQ(job.scene, "builtin:human");
    EXPECT_EQ(job.environment, "builtin:studio");
    EXPECT_EQ(job.lighting.key.direction, glm::vec3(-1.0f, -1.0f, -1.0f));
    EXPECT_EQ(job.lighting.key.color, "#fff5e6");
    EXPECT_EQ(job.lighting.key.intensity, 1.0f);
    EXPECT_EQ(job.lighting.fill.direction, glm::vec3(1.0f, -0.5f, -1.0f));
    EXPECT_EQ(job.lighting.fill.color, "#e6f0ff");
    EXPECT_EQ(job.lighting.fill.intensity, 0.4f);
    EXPECT_EQ(job.lighting.rim.direction, glm::vec3(0.0f, 0.0f, 1.0f));
    EXPECT_EQ(job.lighting.rim.color, "#ffffff");
    EXPECT_EQ(job.lighting.rim.intensity, 0.6f);
    EXPECT_EQ(job.sss.strength, 0.6f);
    EXPECT_EQ(job.sss.widthMetres, 0.012f);  // docs/pipeline.md §5.5
    EXPECT_EQ(job.bloom.threshold, 0.9f);
    EXPECT_EQ(job.bloom.intensity, 0.15f);
    EXPECT_EQ(job.bloom.radius, 0.4f);
    EXPECT_FALSE(job.dof.enabled);
    EXPECT_EQ(job.dof.focalDistance, 1.2f);
    EXPECT_EQ(job.dof.focalRange, 0.3f);
    EXPECT_EQ(job.dof.maxBlur, 8.0f);
    EXPECT_EQ(job.quality, Quality::High);
    EXPECT_EQ(job.morphOrder, MorphOrder::AfterSkinning);  // docs/pipeline.md §5.2
    EXPECT_EQ(job.background, glm::vec4(0.0f));             // docs/pipeline.md: black, alpha 0
    EXPECT_FALSE(job.pose.clipsGiven);
    EXPECT_TRUE(job.pose.morphWeights.empty());
}

// Every key is optional: "{}" is the default job, at the given path.
TEST(JobParse, EmptyObjectIsDefaultJob) {
    const Job job = parseJob("{}", "job.json");
    EXPECT_EQ(job.path, "job.json");
    expectJobsEqual(job, defaultJob());
}

// The docs' complete example reads back every value it states.
TEST(JobParse, FullExample) {
    const Job job = parseJob(kFullExample, "/jobs/shot1/job.json");
    EXPECT_EQ(job.scene, "/jobs/shot1/characters/head.glb");
    EXPECT_EQ(job.environment, "/jobs/shot1/env/studio.hdr");
    EXPECT_EQ(job.camera.position, glm::vec3(0.1f, 1.6f, 0.9f));
    EXPECT_EQ(job.camera.target, glm::vec3(0.0f, 1.5f, 0.0f));
    EXPECT_EQ(job.camera.up, glm::vec3(0.0f, 1.0f, 0.0f));
    EXPECT_EQ(job.camera.fovYDegrees, 25.0f);
    EXPECT_EQ(job.camera.near, 0.1f);
    EXPECT_EQ(job.camera.far, 10.0f);
    EXPECT_EQ(job.width, 1280);
    EXPECT_EQ(job.supersample, 2);
    EXPECT_EQ(job.height, 720);
    EXPECT_EQ(job.quality, Quality::Medium);
    EXPECT_EQ(job.lighting.key.direction, glm::vec3(-1.0f, -0.8f, -1.0f));
    EXPECT_EQ(job.lighting.key.color, "#FFF0E0");  // kept as given
    EXPECT_EQ(job.lighting.key.intensity, 1.5f);
    EXPECT_EQ(job.lighting.fill.intensity, 0.3f);
    EXPECT_EQ(job.lighting.rim.direction, glm::vec3(0.0f, 0.2f, 1.0f));
    EXPECT_EQ(job.lighting.rim.intensity, 0.8f);
    EXPECT_EQ(job.sss.strength, 0.5f);
    EXPECT_EQ(job.sss.widthMetres, 0.01f);
    EXPECT_EQ(job.bloom.threshold, 1.0f);
    EXPECT_EQ(job.bloom.intensity, 0.2f);
    EXPECT_EQ(job.bloom.radius, 0.5f);
    EXPECT_TRUE(job.dof.enabled);
    EXPECT_EQ(job.dof.focalDistance, 0.9f);
    EXPECT_EQ(job.dof.focalRange, 0.2f);
    EXPECT_EQ(job.dof.maxBlur, 6.0f);
    EXPECT_EQ(job.pose.time, 1.25f);
    EXPECT_TRUE(job.pose.clipsGiven);
    ASSERT_EQ(job.pose.clips.size(), 2u);
    EXPECT_EQ(job.pose.clips[0].name, "idle");
    EXPECT_EQ(job.pose.clips[0].weight, 0.7f);
    EXPECT_EQ(job.pose.clips[0].speed, 1.0f);  // defaults of a clip
    EXPECT_EQ(job.pose.clips[0].offset, 0.0f);
    EXPECT_TRUE(job.pose.clips[0].loop);
    EXPECT_EQ(job.pose.clips[1].name, "#1");
    EXPECT_EQ(job.pose.clips[1].weight, 0.3f);
    EXPECT_EQ(job.pose.clips[1].speed, 2.0f);
    EXPECT_EQ(job.pose.clips[1].offset, 0.5f);
    EXPECT_FALSE(job.pose.clips[1].loop);
    // File order, not alphabetical; "mouthSmile_R" is the variant of mouthSmileRight.
    const std::vector<MorphWeightDesc> weights{
        {facsIndex("jawOpen"), 0.4f}, {facsIndex("eyeBlinkLeft"), 1.0f}, {facsIndex("mouthSmileRight"), 0.25f}};
    EXPECT_EQ(job.pose.morphWeights, weights);
    EXPECT_TRUE(job.pose.file.empty());
    EXPECT_EQ(job.morphOrder, MorphOrder::BeforeSkinning);
    EXPECT_FALSE(job.skinning.normalizeWeights);
    EXPECT_EQ(job.textures, TextureEncoding::Ktx2);
    EXPECT_EQ(job.background, glm::vec4(0.1f, 0.2f, 0.3f, 1.0f));
}

// A light given partially keeps the defaults of its other fields.
TEST(JobParse, PartialLightKeepsDefaults) {
    const Job job = parseJob(R"({"lighting": {"fill": {"intensity": 0.25}}})", "job.json");
    EXPECT_EQ(job.lighting.fill.intensity, 0.25f);
    EXPECT_EQ(job.lighting.fill.direction, glm::vec3(1.0f, -0.5f, -1.0f));
    EXPECT_EQ(job.lighting.fill.color, "#e6f0ff");
    expectLightsEqual(job.lighting.key, defaultJob().lighting.key, "key");
}

// "clips": [] is given and empty (the rest pose), unlike an absent "clips".
TEST(JobParse, EmptyClipsAreGiven) {
    const Job job = parseJob(R"({"pose": {"clips": []}})", "job.json");
    EXPECT_TRUE(job.pose.clipsGiven);
    EXPECT_TRUE(job.pose.clips.empty());
}

// Background: hex is sRGB for rgb (0x80 -> 0.21586050) and linear alpha; "#rrggbb" means alpha 1.
TEST(JobParse, BackgroundHex) {
    const Job a = parseJob(R"({"background": "#80808040"})", "job.json");
    EXPECT_NEAR(a.background.r, 0.21586050f, 2e-7f);
    EXPECT_EQ(a.background.g, a.background.r);
    EXPECT_EQ(a.background.a, 64.0f / 255.0f);
    const Job b = parseJob(R"({"background": "#ffffff"})", "job.json");
    EXPECT_EQ(b.background, glm::vec4(1.0f));
}

// An integral number written as a float is an integer; 1920.5 is not.
TEST(JobParse, IntegralFloatIsAnInteger) {
    EXPECT_EQ(parseJob(R"({"output": {"width": 1.024e3}})", "job.json").width, 1024);
    expectError(R"({"output": {"width": 1920.5}})", "job.json: /output/width: expected an integer, got 1920.5");
}

// docs/architecture.md §5: an unknown key names itself and the keys expected there, at any level.
TEST(JobErrors, UnknownKeyIsNamed) {
    expectError(R"({"colour": 1})", "job.json: /colour: unknown key (expected one of: scene, environment,");
    expectError(R"({"bloom": {"treshold": 1}})",
                "job.json: /bloom/treshold: unknown key (expected one of: threshold, intensity, radius)");
    expectError(R"({"lighting": {"key": {"colour": "#ffffff"}}})",
                "job.json: /lighting/key/colour: unknown key (expected one of: direction, color, intensity)");
    expectError(R"({"pose": {"clips": [{"name": "a"}, {"name": "b", "wieght": 1}]}})",
                "job.json: /pose/clips/1/wieght: unknown key");
    expectError(R"({"skinning": {"normalise": false}})",
                "job.json: /skinning/normalise: unknown key (expected one of: normalizeWeights)");
    expectError(R"({"skinning": {"normalizeWeights": 0}})",
                "job.json: /skinning/normalizeWeights: expected true or false, got 0");
    // JSON pointer escaping (RFC 6901) for keys with '/' or '~'.
    expectError(R"({"a/b~": 1})", "job.json: /a~1b~0: unknown key");
}

// docs/architecture.md §5's own example, and a wrong type in each kind of reader, with its JSON path.
TEST(JobErrors, WrongTypeNamesPath) {
    EXPECT_EQ(parseError(R"({"lighting": {"key": {"intensity": "bright"}}})"),
              "job.json: /lighting/key/intensity: expected a number, got \"bright\"");
    expectError(R"({"output": {"width": "1920"}})", "job.json: /output/width: expected an integer, got \"1920\"");
    expectError(R"({"dof": {"enabled": 1}})", "job.json: /dof/enabled: expected true or false, got 1");
    expectError(R"({"scene": 3})", "job.json: /scene: expected a string, got 3");
    expectError(R"({"camera": {"position": [0, 1]}})",
                "job.json: /camera/position: expected an array of 3 numbers, got [0,1]");
    expectError(R"({"camera": {"target": [0, null, 1]}})", "job.json: /camera/target/1: expected a number, got null");
    expectError(R"({"bloom": [1]})", "job.json: /bloom: expected an object, got [1]");
    expectError(R"({"quality": "ultra"})", "job.json: /quality: expected one of \"high\", \"medium\", \"low\", got \"ultra\"");
    expectError(R"({"morphOrder": 0})", "job.json: /morphOrder: expected one of \"afterSkinning\", \"beforeSkinning\"");
    expectError(R"({"textures": "png"})", "job.json: /textures: expected one of \"asLoaded\", \"ktx2\"");
    expectError(R"({"lighting": {"rim": {"color": "white"}}})",
                "job.json: /lighting/rim/color: expected a colour \"#rrggbb\", got \"white\"");
    expectError(R"({"lighting": {"rim": {"color": "#ffffff80"}}})", "/lighting/rim/color: expected a colour \"#rrggbb\"");
    expectError(R"({"background": "#gg0000"})", "job.json: /background: expected a colour");
    expectError(R"({"background": [0, 0, 0]})", "job.json: /background: expected a colour \"#rrggbb\", \"#rrggbbaa\" or an array of 4 numbers");
    expectError(R"({"pose": {"clips": {}}})", "job.json: /pose/clips: expected an array of clips, got {}");
    expectError(R"({"pose": {"clips": [{"weight": 1}]}})", "job.json: /pose/clips/0: missing required key \"name\"");
}

// Ranges from docs/job.md, each naming the value, the path and the range.
TEST(JobErrors, OutOfRangeNamesPathAndRange) {
    EXPECT_EQ(parseError(R"({"output": {"width": 0}})"), "job.json: /output/width: 0 is out of range [1, 16384]");
    expectError(R"({"output": {"height": 16385}})", "job.json: /output/height: 16385 is out of range [1, 16384]");
    expectError(R"({"output": {"height": 99999999999999999999}})", "/output/height: 1e+20 is out of range [1, 16384]");
    expectError(R"({"output": {"supersample": 9}})", "job.json: /output/supersample: 9 is out of range [1, 8]");
    expectError(R"({"camera": {"fovY": 180}})", "job.json: /camera/fovY: 180 is out of range (0, 180)");
    expectError(R"({"camera": {"near": 0}})", "job.json: /camera/near: 0 is out of range: expected > 0");
    expectError(R"({"sss": {"strength": 1.5}})", "job.json: /sss/strength: 1.5 is out of range [0, 1]");
    expectError(R"({"sss": {"width": 0}})", "job.json: /sss/width: 0 is out of range: expected > 0");
    expectError(R"({"bloom": {"threshold": -0.1}})", "job.json: /bloom/threshold: -0.1 is out of range: expected >= 0");
    expectError(R"({"bloom": {"radius": 1.01}})", "job.json: /bloom/radius: 1.01 is out of range [0, 1]");
    expectError(R"({"dof": {"maxBlur": 65}})", "job.json: /dof/maxBlur: 65 is out of range [0, 64]");
    expectError(R"({"dof": {"focalRange": 0}})", "job.json: /dof/focalRange: 0 is out of range: expected > 0");
    expectError(R"({"lighting": {"key": {"intensity": -1}}})", "job.json: /lighting/key/intensity: -1 is out of range: expected >= 0");
    expectError(R"({"pose": {"clips": [{"name": "a", "weight": -1}]}})", "job.json: /pose/clips/0/weight: -1 is out of range");
    expectError(R"({"background": [0, 0, -1, 1]})", "job.json: /background/2: -1 is out of range: expected >= 0");
}

// A number beyond float range is not silently made infinite; one beyond double range is malformed.
TEST(JobErrors, NonFiniteNumbers) {
    expectError(R"({"pose": {"time": 1e39}})", "job.json: /pose/time: 1e+39 is not a finite float");
    expectError(R"({"pose": {"time": 1e400}})", "job.json: malformed JSON: number overflow parsing '1e400'");
    expectError(R"({"pose": {"time": NaN}})", "job.json: malformed JSON at line 1");
}

// The view frame must exist, and far must lie beyond near; the message names the key given.
TEST(JobErrors, CameraConsistency) {
    expectError(R"({"camera": {"up": [0, 0, 0]}})", "job.json: /camera/up: [0,0,0] is not a direction");
    expectError(R"({"camera": {"position": [0, 1.55, 0], "target": [0, 1.55, 0]}})",
                "job.json: /camera/target: the camera's target equals its position");
    expectError(R"({"camera": {"position": [0, 0, 0], "target": [0, 2, 0]}})",
                "job.json: /camera/target: up is parallel to the view direction");
    expectError(R"({"camera": {"position": [0, 1, 1], "target": [0, 1, 0], "up": [0, 0, 3]}})",
                "job.json: /camera/up: up is parallel to the view direction");
    expectError(R"({"camera": {"near": 1, "far": 0.5}})", "job.json: /camera/far: 0.5 must be greater than near (1)");
    expectError(R"({"camera": {"near": 30}})", "job.json: /camera/near: 30 must be less than far (20)");
}

// A near plane the depth buffer can resolve: at least kMinCameraNear, with finite projection terms.
TEST(JobErrors, CameraNearMustLeaveDepthResolvable) {
    expectError(R"({"camera": {"near": 1e-30}})", "job.json: /camera/near: 1e-30 is below the smallest near plane, 1e-06");
    expectError(R"({"camera": {"near": 1e-7, "far": 10}})", "job.json: /camera/near: 1e-07 is below the smallest near plane");
    EXPECT_EQ(parseError(R"({"camera": {"near": 1e-6, "far": 1000}})"), "");
    expectError(R"({"camera": {"near": 1e-3, "far": 3e38}})", "job.json: /camera/far: near 0.001 and far 3e+38 give a projection that is not finite");
}

// Values derived from finite fields must be finite too: the clip weights' sum, each clip's time.
TEST(JobErrors, DerivedPoseValuesMustBeFinite) {
    expectError(R"({"pose": {"clips": [{"name": "a", "weight": 3e38}, {"name": "b", "weight": 3e38}]}})",
                "job.json: /pose/clips/1/weight: the clip weights sum to inf");
    expectError(R"({"pose": {"time": 1e30, "clips": [{"name": "a", "speed": 3e38}]}})",
                "job.json: /pose/clips/0/speed: time 1e+30 x speed 3e+38 + offset 0 is inf; a clip's time must be finite");
    // A clip of weight 0 is not sampled, so its time does not matter.
    EXPECT_EQ(parseError(R"({"pose": {"time": 1e30, "clips": [{"name": "a", "speed": 3e38, "weight": 0}]}})"), "");
    PoseDesc pose;
    pose.clips = {ClipDesc{"a", 1.0f, 2.0f, 0.0f, true}};
    EXPECT_EQ(clipWithNonFiniteTime(pose, 3e38f), 0);
    EXPECT_EQ(clipWithNonFiniteTime(pose, 1e37f), -1);
}

// Malformed JSON reports line, column and byte offset; the top level must be an object.
TEST(JobErrors, MalformedJson) {
    expectError("{\n  \"scene\": \"a.gltf\",\n  }\n", "job.json: malformed JSON at line 3, column 3 (byte 26): syntax error");
    expectError(R"({"a": tru})", "job.json: malformed JSON at line 1, column 10 (byte 10): syntax error while parsing value");
    expectError("", "job.json: malformed JSON at line 1, column 1 (byte 1): syntax error");
    expectError("[1, 2]", "job.json: expected a JSON object at the top level, got [1,2]");
    expectError(R"("builtin:human")", "job.json: expected a JSON object at the top level");
}

// A key given twice is an error, not "the last one wins".
TEST(JobErrors, DuplicateKey) {
    expectError(R"({"bloom": {"radius": 0.1, "radius": 0.2}})", "job.json: /bloom/radius: duplicate key");
    expectError(R"({"pose": {"clips": [{"name": "a"}, {"name": "b", "name": "c"}]}})",
                "job.json: /pose/clips/1/name: duplicate key");
    // The same key in two different objects is fine.
    EXPECT_EQ(parseError(R"({"bloom": {"intensity": 0.1}, "dof": {"maxBlur": 1}, "lighting": {"key": {"intensity": 1}, "fill": {"intensity": 1}}})"),
              "");
}

// An unknown FACS name is an error naming it; weights lie in [0, 1].
// A name that is not a FACS name is a morph target's own name, checked against the scene when the
// pose is evaluated (ref/pose/pose_test.cpp); the reader keeps it as spelled.
TEST(JobErrors, MorphWeightNames) {
    const Job job = parseJob(R"({"pose": {"morphWeights": {"jawOpen": 0.5, "Angry": 1}}})", "job.json");
    ASSERT_EQ(job.pose.morphWeights.size(), 2u);
    EXPECT_EQ(job.pose.morphWeights[1], MorphWeightDesc("Angry", 1.0f));
    EXPECT_EQ(job.pose.morphWeights[1].facs, -1);
    expectError(R"({"pose": {"morphWeights": {"": 0.5}}})", "job.json: /pose/morphWeights/: an empty morph target name");
    expectError(R"({"pose": {"morphWeights": {"jawOpen": 1.5}}})",
                "job.json: /pose/morphWeights/jawOpen: 1.5 is out of range [0, 1]");
    expectError(R"({"pose": {"morphWeights": [0.5]}})", "job.json: /pose/morphWeights: expected an object");
    // Two spellings of one weight.
    expectError(R"({"pose": {"morphWeights": {"eyeBlinkLeft": 1, "eyeBlink_L": 0.5}}})",
                "job.json: /pose/morphWeights/eyeBlink_L: names eyeBlinkLeft, which is already set");
}

// ref/scene/facs.h matching: "eyeBlink_L" and "EyeBlinkRight" name FACS weights, kept in file order.
TEST(JobParse, FacsVariantAccepted) {
    const Job job = parseJob(R"({"pose": {"morphWeights": {"eyeBlink_L": 0.75, "EyeBlinkRight": 0}}})", "job.json");
    ASSERT_EQ(job.pose.morphWeights.size(), 2u);
    EXPECT_EQ(job.pose.morphWeights[0].facs, facsIndex("eyeBlinkLeft"));
    EXPECT_EQ(kFacsNames[job.pose.morphWeights[0].facs], "eyeBlinkLeft");
    EXPECT_EQ(job.pose.morphWeights[0].weight, 0.75f);
    EXPECT_EQ(kFacsNames[job.pose.morphWeights[1].facs], "eyeBlinkRight");
    EXPECT_EQ(job.pose.morphWeights[1].weight, 0.0f);
}

// Relative paths resolve against the job file's folder; absolute and builtin: ones stay as given.
TEST(JobPaths, RelativePathsResolveAgainstJobFolder) {
    const Job job = parseJob(R"({"scene": "../assets/./head.gltf", "environment": "sky.hdr",
                                 "pose": {"file": "poses/p.json"}})",
                             "/work/jobs/shot1/job.json");
    EXPECT_EQ(job.scene, "/work/jobs/assets/head.gltf");
    EXPECT_EQ(job.environment, "/work/jobs/shot1/sky.hdr");
    EXPECT_EQ(job.pose.file, "/work/jobs/shot1/poses/p.json");

    const Job abs = parseJob(R"({"scene": "/data/head.glb", "environment": "builtin:studio"})", "/work/jobs/job.json");
    EXPECT_EQ(abs.scene, "/data/head.glb");
    EXPECT_EQ(abs.environment, "builtin:studio");
    // A job in the current folder leaves relative paths relative to it.
    EXPECT_EQ(parseJob(R"({"scene": "head.glb"})", "job.json").scene, "head.glb");
    EXPECT_EQ(parseJob(R"({"scene": "head.glb"})", "jobs/job.json").scene, "jobs/head.glb");
}

// Only the built-ins that exist are accepted, and a path may not be empty.
TEST(JobPaths, UnknownBuiltinAndEmptyPath) {
    expectError(R"({"scene": "builtin:robot"})", "job.json: /scene: \"builtin:robot\" is not a built-in (expected builtin:human)");
    expectError(R"({"environment": "builtin:human"})", "job.json: /environment: \"builtin:human\" is not a built-in (expected builtin:studio)");
    expectError(R"({"scene": ""})", "job.json: /scene: expected a non-empty string");
}

// loadJob reads the file and resolves against its folder; a missing file is named.
TEST(JobPaths, LoadJobFromFile) {
    const TempDir dir;
    const std::string path = (dir.path() / "job.json").string();
    writeFileAtomic(path, R"({"scene": "head.glb", "output": {"width": 64, "height": 32}})");
    const Job job = loadJob(path);
    EXPECT_EQ(job.path, path);
    EXPECT_EQ(job.scene, (dir.path() / "head.glb").string());
    EXPECT_EQ(job.width, 64);
    EXPECT_EQ(job.height, 32);

    const std::string missing = (dir.path() / "missing.json").string();
    try {
        loadJob(missing);
        ADD_FAILURE() << "no error for a missing job file";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find(missing + ": cannot read"), std::string::npos) << e.what();
    }
}

// The files a job names are regular files: a FIFO, a device or a folder is refused naming the
// job and the field, before anything opens them; the job file itself too.
TEST(JobPaths, JobFilesThatAreNotRegularFilesAreRefusedNamingTheField) {
    const TempDir dir;
    const std::string fifo = (dir.path() / "env.hdr").string();
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    const std::string path = (dir.path() / "job.json").string();
    const auto check = [&](const std::string& text) {
        writeFileAtomic(path, text);
        try {
            checkJobFiles(loadJob(path));
        } catch (const InputError& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    EXPECT_EQ(check(R"({"environment": "env.hdr"})"), path + ": /environment: " + fifo + ": cannot read: not a regular file (a FIFO)");
    EXPECT_EQ(check(R"({"scene": "/dev/zero"})"), path + ": /scene: /dev/zero: cannot read: not a regular file (a character device)");
    EXPECT_EQ(check(R"({"pose": {"file": "/dev/zero"}})"), path + ": /pose/file: /dev/zero: cannot read: not a regular file (a character device)");
    EXPECT_EQ(check(R"({"scene": "."})"), path + ": /scene: " + dir.path().string() + "/: cannot read: not a regular file (a directory)");
    EXPECT_EQ(check(R"({"scene": "builtin:human", "environment": "builtin:studio"})"), "");
    try {
        loadJob(fifo);
        ADD_FAILURE() << "a FIFO read as a job";
    } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()), fifo + ": cannot read: not a regular file (a FIFO)");
    }
}

// A PoseFrame file replaces the clips and the time, so giving both is an error.
TEST(JobErrors, PoseFileWithClipsOrTime) {
    expectError(R"({"pose": {"file": "p.json", "clips": [{"name": "idle"}]}})",
                "job.json: /pose/file: cannot be combined with /pose/clips");
    expectError(R"({"pose": {"time": 2, "file": "p.json"}})", "job.json: /pose/file: cannot be combined with /pose/time");
    // morphWeights may accompany a pose file.
    const Job job = parseJob(R"({"pose": {"file": "p.json", "morphWeights": {"jawOpen": 1}}})", "job.json");
    EXPECT_EQ(job.pose.file, "p.json");
    EXPECT_EQ(job.pose.morphWeights.size(), 1u);
}

// jobToJson writes every key, and parseJob reads it back to the same job, field by field.
TEST(JobRoundTrip, NonDefaultJob) {
    Job job = parseJob(kFullExample, "/jobs/shot1/job.json");
    job.lighting.fill.intensity = 0.1f;           // not a short decimal as a double
    job.camera.position = {1.0f / 3.0f, 1.6f, -0.7f};
    job.background = {0.0f, 1e-7f, 65504.0f, 0.5f};
    const std::string text = jobToJson(job);
    const Job back = parseJob(text, "/jobs/shot1/job.json");
    expectJobsEqual(back, job);
    // Stable: writing the parsed job gives the same bytes.
    EXPECT_EQ(jobToJson(back), text);
}

// The default job and a pose-file job round-trip too (file without time and clips).
TEST(JobRoundTrip, DefaultAndPoseFileJobs) {
    const Job def = defaultJob();
    expectJobsEqual(parseJob(jobToJson(def), "job.json"), def);

    Job withFile = defaultJob();
    withFile.pose.file = "/poses/frame12.json";
    withFile.pose.morphWeights = {{facsIndex("tongueOut"), 0.5f}};
    withFile.quality = Quality::Low;
    expectJobsEqual(parseJob(jobToJson(withFile), "job.json"), withFile);

    Job restPose = defaultJob();
    restPose.pose.clipsGiven = true;  // "clips": [] survives the round trip
    expectJobsEqual(parseJob(jobToJson(restPose), "job.json"), restPose);
}

// The written form: 2-space pretty JSON in docs/job.md's key order, floats as short decimals.
TEST(JobRoundTrip, WrittenFormIsPrettyAndOrdered) {
    const std::string text = jobToJson(defaultJob());
    EXPECT_EQ(text.rfind("{\n  \"scene\": \"builtin:human\",\n  \"environment\": \"builtin:studio\",\n  \"camera\": {\n    \"position\": [0.0, 1.62, 0.75],\n", 0), 0u) << text;
    const char* order[] = {"\"scene\"", "\"environment\"", "\"camera\"", "\"output\"", "\"quality\"", "\"lighting\"",
                           "\"sss\"", "\"bloom\"", "\"dof\"", "\"pose\"", "\"morphOrder\"", "\"textures\"", "\"background\""};
    size_t at = 0;
    for (const char* key : order) {
        const size_t found = text.find(std::string("\n  ") + key, at);
        ASSERT_NE(found, std::string::npos) << key << " missing or out of order in\n" << text;
        at = found;
    }
    EXPECT_NE(text.find("\"intensity\": 0.15"), std::string::npos) << text;
    EXPECT_NE(text.find("\"color\": \"#fff5e6\""), std::string::npos) << text;
    EXPECT_EQ(text.find("\"clips\""), std::string::npos) << "absent clips must stay absent";
}

}  // namespace
}  // namespace ohref::ref
