// ref/scene/scene.h: the character ohref renders, as plain data, whatever it was loaded from.
//
// A Scene is glTF 2.0's model reduced to what the OpenHuman frame uses (docs/pipeline.md §2):
// a node hierarchy, meshes of triangle primitives with morph targets, skins, metallic-roughness
// materials with decoded RGBA8 textures and their samplers, and animations. Both the glTF loader
// (ref/scene/gltf_loader.h) and the built-in human (ref/scene/builtin/builtin_human.h) produce it, and
// ref/scene/gltf_export.h writes it back as a .glb. Everything is already validated when a Scene
// exists: indices are in range, joints are within their skin, positions are finite, every
// primitive has normals (flat ones when the file had none) and tangents (generated from
// TEXCOORD_0 when the file had none, see docs/scene.md).
//
// This header holds no behaviour beyond small helpers; loading, posing and skinning are elsewhere.
#pragma once

#include "raster/image.h"
#include "ref/io/ktx2.h"
#include "shading/texture.h"

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace ohref::ref {

// GL enums, as glTF stores them.
enum class Wrap : int { Repeat = 10497, ClampToEdge = 33071, MirroredRepeat = 33648 };
enum class Filter : int {
    Nearest = 9728,
    Linear = 9729,
    NearestMipmapNearest = 9984,
    LinearMipmapNearest = 9985,
    NearestMipmapLinear = 9986,
    LinearMipmapLinear = 9987,
};

struct Sampler {
    Wrap wrapS = Wrap::Repeat;
    Wrap wrapT = Wrap::Repeat;
    Filter magFilter = Filter::Linear;
    Filter minFilter = Filter::LinearMipmapLinear;
    friend bool operator==(const Sampler&, const Sampler&) = default;
};

// A decoded image: RGBA8, row 0 = top row of the file (glTF UV (0,0)). For PNG and JPEG, whether
// it holds sRGB or linear data is decided by the material slot that uses it, not by the image,
// and the frame builds its mip chain. A KTX2 texture of BC7 or BC5 blocks (docs/scene.md "KTX2")
// carries the file's own levels in `levels`, decoded to linear float as the GPU samples its
// format (BC7 sRGB per texel through the exact table, BC7 UNORM as byte / 255, BC5 as the
// specification's float), whatever the slot; `image` then holds level 0 in 8 bits (BC7 exactly,
// BC5 rounded), which only the export and ohref-gles read.
// An image in a format ohref does not decode (Basis Universal KTX2, other KTX2 formats) loads
// without pixels: `undecodable` then says so ("<file>: image 0 (...): ... Basis Universal data;
// transcode it to BC7/BC5 KTX2 offline ..."), and whatever needs its texels (shading, the GLES
// upload, the export) throws it as an InputError (requireDecoded). Skinning, posing and
// geometry passes never look at it.
struct Texture {
    std::string name;
    raster::Image<raster::Rgba8> image;
    std::shared_ptr<const shading::Texture2D> levels;  // KTX2 BC7/BC5 only; null otherwise
    // KTX2 BC7/BC5 only (null otherwise): the file's format and its levels' block bytes
    // (decompressed when the file was Zstandard), for a GPU backend's compressed upload and
    // `export-scene --ktx2`. `levels` above is their decode.
    std::shared_ptr<const Ktx2Texture> compressed;
    std::string format = "RGBA8";  // made in code; "PNG", "JPEG", "KTX2 BC7_SRGB", "KTX2 BC7_UNORM", "KTX2 BC5_UNORM"
    std::string undecodable;       // empty: `image` holds the texels
};

// Throws InputError(t.undecodable) when `t` has no texels.
void requireDecoded(const Texture& t);

// One texture slot of a material. `texture < 0` means the slot is empty.
struct TextureRef {
    int texture = -1;   // index into Scene::textures
    int texCoord = 0;   // TEXCOORD_n; ohref reads TEXCOORD_0 and TEXCOORD_1
    Sampler sampler;
    float scale = 1.0f;  // normalTexture.scale or occlusionTexture.strength; 1 otherwise
    // KHR_texture_transform on this textureInfo (docs/scene.md): uv' = T(offset)·R(rotation)·
    // S(transformScale)·uv, shading/texture.h applyTextureTransform. (`scale` is taken by the
    // normal scale above, hence the longer name.) `hasTransform` says the file gave the
    // extension (even with identity values), so the export writes it back.
    glm::vec2 offset{0.0f}, transformScale{1.0f};
    float rotation = 0.0f;  // radians
    bool hasTransform = false;
    // The extension's texCoord overrides textureInfo.texCoord: `texCoord` above is already the
    // set to read, and this keeps the textureInfo's own value (the fallback for readers without
    // the extension) for the export; -1 when the extension gives no texCoord.
    int texCoordFallback = -1;
    bool valid() const { return texture >= 0; }
};

enum class AlphaMode { Opaque, Mask, Blend };

struct Material {
    std::string name;
    glm::vec4 baseColorFactor{1.0f};
    float metallicFactor = 1.0f;
    float roughnessFactor = 1.0f;
    glm::vec3 emissiveFactor{0.0f};
    float emissiveStrength = 1.0f;  // KHR_materials_emissive_strength
    TextureRef baseColorTexture;          // sRGB
    TextureRef metallicRoughnessTexture;  // linear: G roughness, B metallic
    TextureRef normalTexture;             // linear, tangent space
    TextureRef occlusionTexture;          // linear: R occlusion
    TextureRef emissiveTexture;           // sRGB
    AlphaMode alphaMode = AlphaMode::Opaque;
    float alphaCutoff = 0.5f;
    bool doubleSided = false;
    bool sss = false;  // extras.sss: a skin material (docs/pipeline.md §2)
};

// Deltas of one morph target; a channel the target does not have is empty.
struct MorphTarget {
    std::vector<glm::vec3> positions;
    std::vector<glm::vec3> normals;
    std::vector<glm::vec3> tangents;
};

// A triangle list. Non-indexed glTF primitives get indices 0..n-1; strips and fans are
// converted to lists by the loader. All vertex arrays have `positions.size()` entries, except
// the optional ones, which are empty when absent (uv1, colors, joints and weights).
struct Primitive {
    std::vector<glm::vec3> positions;
    std::vector<glm::vec3> normals;
    std::vector<glm::vec4> tangents;  // xyz tangent, w handedness (+1 or -1)
    std::vector<glm::vec2> uv0;       // (0,0) when the file has no TEXCOORD_0
    std::vector<glm::vec2> uv1;
    std::vector<glm::vec4> colors;    // COLOR_0 as linear RGBA
    std::vector<glm::uvec4> joints;   // indices into the skin's joint list
    std::vector<glm::vec4> weights;   // as stored (normalized integers already decoded)
    std::vector<std::uint32_t> indices;
    int material = -1;                // -1: glTF's default material
    std::vector<MorphTarget> targets;
    // The file had no NORMAL (glTF §3.7.2.1: flat normals). The loader has un-indexed the
    // primitive (triangle i is vertices 3i, 3i+1, 3i+2) and given `normals` the bind pose's face
    // normals; skinning gives each posed triangle its own face normal (ref/pose/skinning.h).
    bool flatNormals = false;
};

struct Mesh {
    std::string name;
    std::vector<Primitive> primitives;
    std::vector<std::string> targetNames;  // mesh.extras.targetNames; may be empty
    std::vector<float> weights;            // mesh.weights (default morph weights)
    // For each morph target, the FACS weight 0..51 (ref/scene/facs.h) it carries, or -1: a target
    // with no FACS name, or a second one for the same FACS weight, has a weight of its own
    // (PoseFrame::targetWeights, docs/pose.md "Morph targets").
    std::vector<int> targetFacs;
};

struct Node {
    std::string name;
    int parent = -1;
    std::vector<int> children;
    // Local transform: TRS, or a matrix when the file gave one (then it is not animated).
    glm::vec3 translation{0.0f};
    glm::quat rotation{1.0f, 0.0f, 0.0f, 0.0f};  // glm::quat(w, x, y, z)
    glm::vec3 scale{1.0f};
    std::optional<glm::mat4> matrix;
    int mesh = -1;
    int skin = -1;
    std::vector<float> weights;  // node.weights: the mesh's default morph weights on this node; may be empty
    bool background = false;  // extras.background (docs/pipeline.md §5.6, DoF)
    // MSFT_lod (docs/scene.md "LOD groups"): the nodes of this node's lower levels of detail,
    // level 1 first. Each is a node outside every hierarchy; ref/scene/lod.h selects one.
    std::vector<int> lodLevels;
    // Set by ref/scene/lod.h selectLod: the LOD group (its level-0 node) whose drawn level this
    // mesh node belongs to; its meshes are culled together against the group's box. -1: none.
    int lodGroup = -1;
};

struct Skin {
    std::string name;
    std::vector<int> joints;              // node indices
    std::vector<glm::mat4> inverseBind;   // one per joint (identity when the file has none)
    int skeleton = -1;
};

enum class Interpolation { Linear, Step, CubicSpline };
enum class AnimPath { Translation, Rotation, Scale, Weights };

struct AnimationSampler {
    std::vector<float> input;   // key times, seconds, strictly increasing
    // Key values, flattened: per key `components` floats (x3 for CUBICSPLINE: in-tangent,
    // value, out-tangent, as glTF stores them). Rotations are (x, y, z, w) as in glTF.
    std::vector<float> output;
    int components = 0;  // 3 translation/scale, 4 rotation, number of targets for weights
    Interpolation interpolation = Interpolation::Linear;
};

struct AnimationChannel {
    int sampler = 0;
    int node = -1;
    AnimPath path = AnimPath::Translation;
};

struct Animation {
    std::string name;
    std::vector<AnimationSampler> samplers;
    std::vector<AnimationChannel> channels;
    float duration() const;  // last key time over all samplers; 0 when empty
};

struct Scene {
    std::string source;  // file path or "builtin:human", for messages
    std::vector<Node> nodes;
    std::vector<int> roots;  // nodes of the glTF default scene, in order
    std::vector<Mesh> meshes;
    std::vector<Skin> skins;
    std::vector<Material> materials;
    std::vector<Texture> textures;
    std::vector<Animation> animations;

    int findAnimation(const std::string& name) const;  // -1 when absent
    int findNode(const std::string& name) const;       // -1 when absent
};

// glTF's local transform M = T·R·S.
glm::mat4 trsMatrix(const glm::vec3& translation, const glm::quat& rotation, const glm::vec3& scale);

// glm::mat4 of a node's local transform (its matrix, or T·R·S).
glm::mat4 localMatrix(const Node& node);

}  // namespace ohref::ref
