// ref/scene/job.h: the render job, a JSON file whose keys mirror the engine SDK (docs/job.md).
//
// Every key is optional and defaults to the engine's value (docs/pipeline.md §3). Parsing is
// strict: an unknown key is an error naming it, a wrong type or an out-of-range value is an error
// with its JSON path ("job.json: /lighting/key/intensity: expected a number, got \"bright\"").
// Paths inside the job (scene, environment, pose file) are resolved relative to the job file.
// Colours are kept as given (sRGB hex) and converted to linear by their users
// (shading/color.h); this unit does no rendering math.
#pragma once

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace ohref::ref {

struct PoseFrame;  // ref/pose/pose.h

enum class Quality { High, Medium, Low };
enum class MorphOrder { AfterSkinning, BeforeSkinning };

// How the scene's textures are used (docs/job.md "textures"): as the file gives them, or each
// re-encoded as a KTX2 of its slot's format, as `export-scene --ktx2` writes them
// (ref/scene/texture_file.h compressSceneTextures).
enum class TextureEncoding { AsLoaded, Ktx2 };

struct LightDesc {
    glm::vec3 direction{0.0f, 0.0f, 1.0f};  // the direction the light travels
    std::string color = "#ffffff";          // sRGB hex, "#rrggbb"
    float intensity = 1.0f;
};

struct Lighting {
    LightDesc key{{-1.0f, -1.0f, -1.0f}, "#fff5e6", 1.0f};
    LightDesc fill{{1.0f, -0.5f, -1.0f}, "#e6f0ff", 0.4f};
    LightDesc rim{{0.0f, 0.0f, 1.0f}, "#ffffff", 0.6f};
};

struct CameraDesc {
    glm::vec3 position{0.0f, 1.62f, 0.75f};
    glm::vec3 target{0.0f, 1.55f, 0.0f};
    glm::vec3 up{0.0f, 1.0f, 0.0f};
    float fovYDegrees = 30.0f;
    float near = 0.05f;
    float far = 20.0f;
};

struct SssDesc {
    float strength = 0.6f;
    float widthMetres = 0.012f;  // job key "width"
};

struct BloomDesc {
    float threshold = 0.9f;
    float intensity = 0.15f;
    float radius = 0.4f;
};

struct DofDesc {
    bool enabled = false;
    float focalDistance = 1.2f;
    float focalRange = 0.3f;
    float maxBlur = 8.0f;
};

// One animation clip sampled at the pose time and blended by weight.
struct ClipDesc {
    std::string name;  // glTF animation name, or "#N" for the N-th animation
    float weight = 1.0f;
    float speed = 1.0f;     // clip time = pose time * speed + offset
    float offset = 0.0f;
    bool loop = true;       // wrap clip time into [0, duration)
};

// One entry of a job's pose.morphWeights: a FACS weight, or a morph target's own name.
struct MorphWeightDesc {
    int facs = -1;     // FACS index 0..51; -1: `name` is the name of morph targets that carry no FACS weight
    std::string name;  // a FACS weight's canonical name (kFacsNames), or the target name as the job spells it
    float weight = 0.0f;
    MorphWeightDesc() = default;
    MorphWeightDesc(int facsIndex, float w);          // a FACS weight
    MorphWeightDesc(std::string targetName, float w);  // by name: a FACS weight when the name maps to one
    bool operator==(const MorphWeightDesc&) const = default;
};

struct PoseDesc {
    float time = 0.0f;  // seconds
    // Clips to blend. Empty (the default) means: the scene's first animation, weight 1, if any.
    std::vector<ClipDesc> clips;
    bool clipsGiven = false;  // "clips": [] explicitly means the rest pose
    // Explicit morph weights by name, applied after the clips, in file order; each in [0, 1]. A
    // FACS name sets that FACS weight; any other name sets the targets of that name which carry
    // no FACS weight (resolved against the scene when the pose is evaluated, docs/job.md).
    std::vector<MorphWeightDesc> morphWeights;
    std::string file;  // a PoseFrame JSON (ref/pose/pose_file.h); replaces clips and time when set
    // A PoseFrame handed over in memory (a pose stream's entry, `render --poses`,
    // ref/pose/pose_stream.h); replaces clips, time and file when set. Not a job key.
    std::shared_ptr<const PoseFrame> given;
};

// How skinned vertices are read (docs/job.md `skinning`).
struct SkinningDesc {
    // glTF 2.0 §3.7.3.3: WEIGHTS_0 must sum to one. true: the loader divides those that do not
    // (by more than 1e-3) by their sum; false: they are used as stored (docs/scene.md).
    bool normalizeWeights = true;
};

// Where a character of a multi-character job stands (docs/job.md `characters`): world =
// T(translation) · R(rotation) · S(scale) · the character's own world matrices.
struct CharacterTransform {
    glm::vec3 translation{0.0f};
    glm::quat rotation{1.0f, 0.0f, 0.0f, 0.0f};  // glm::quat(w, x, y, z); the job gives [x, y, z, w], unit within 1e-3
    float scale = 1.0f;                           // uniform, finite, > 0
    bool identity() const;
    glm::mat4 matrix() const;  // T·R·S with the rotation normalised
};

// One character of a job: the per-character keys of docs/job.md `characters` (the one-character
// form keeps them at the top level: scene, pose, morphOrder, lod).
struct CharacterDesc {
    // Optional: how pose stream lines and `ohref pose --character` may name it besides its index
    // ("" for none; unique within the job, not all digits).
    std::string name;
    std::string scene = "builtin:human";
    CharacterTransform transform;
    PoseDesc pose;
    MorphOrder morphOrder = MorphOrder::AfterSkinning;
    int lod = 0;  // the MSFT_lod level drawn (0: the full detail; past the last level: the last)
};

struct Job {
    std::string path;         // the job file, or "builtin:default", for messages
    std::string scene = "builtin:human";
    std::string environment = "builtin:studio";
    CameraDesc camera;
    int width = 1920;
    int height = 1080;
    int supersample = 1;  // output.supersample: K, the forward pass and SSS at K× per axis (docs/job.md)
    Quality quality = Quality::High;
    Lighting lighting;
    SssDesc sss;
    BloomDesc bloom;
    DofDesc dof;
    PoseDesc pose;
    MorphOrder morphOrder = MorphOrder::AfterSkinning;
    int lod = 0;  // the one-character form's MSFT_lod level (CharacterDesc::lod)
    // The multi-character form (docs/job.md `characters`): empty for the one-character form,
    // whose character is `scene`, `pose`, `morphOrder` and `lod` above at the identity transform.
    std::vector<CharacterDesc> characters;
    SkinningDesc skinning;
    TextureEncoding textures = TextureEncoding::AsLoaded;
    glm::vec4 background{0.0f, 0.0f, 0.0f, 0.0f};  // linear RGBA clear colour
    // The implementation profile to render as (docs/profiles.md): "" (the reference), a built-in
    // name, or a profile file's path (resolved against the job's folder).
    std::string profile;
};

// The smallest camera near plane: below it the depth buffer cannot resolve depth (docs/job.md).
inline constexpr float kMinCameraNear = 1e-6f;

// The first clip with a positive weight whose time (pose time × speed + offset, in float, as
// the pose is evaluated) is not finite at `time`; -1 when every one is.
int clipWithNonFiniteTime(const PoseDesc& pose, float time);

// The job's characters in draw order: `characters`, or the one-character form's single character.
std::vector<CharacterDesc> jobCharacters(const Job& job);
// The JSON pointer of character `index`'s key `key` ("/characters/1/scene"; "/scene" for the
// one-character form), for messages.
std::string characterPointer(const Job& job, std::size_t index, const std::string& key);
// The job as character `index` sees it: its scene, pose, morphOrder and lod at the top level
// (what the pose evaluation and the loader read), `characters` emptied.
Job characterJob(const Job& job, std::size_t index);

// The character `key` names: its index ("1") or its name (CharacterDesc::name). Throws
// InputError "<what> <key>: names no character of job.json (expected 0 or alice, 1)".
std::size_t characterIndex(const Job& job, const std::string& key, const std::string& what);
// The keys of the job's characters, for messages: "0 or alice, 1".
std::string characterKeys(const Job& job);

// Sets the pose time of every character (`pose.time`, or each of `characters`' own): a sequence's
// frame time (`render --frames`).
void setPoseTime(Job& job, float time);

// The built-in default job: builtin:human in builtin:studio with the engine's defaults.
Job defaultJob();

// Parses a job file. Throws InputError naming the file and JSON path on any problem.
// Relative paths in it come back resolved against the job file's folder.
Job loadJob(const std::string& path);

// Parses job JSON text; `path` is used for messages and to resolve relative paths.
Job parseJob(const std::string& jsonText, const std::string& path);

// Checks that the files the job names (scene, environment, pose.file; not the built-ins) are
// regular files within their size limits (ref/io/input_file.h), before anything opens them.
// Throws InputError naming the job and the field, e.g.
//   "job.json: /environment: env.hdr: cannot read: not a regular file (a FIFO)".
void checkJobFiles(const Job& job);

// The job as JSON, every key written out (what `export-scene` puts in job.json).
std::string jobToJson(const Job& job);

}  // namespace ohref::ref
