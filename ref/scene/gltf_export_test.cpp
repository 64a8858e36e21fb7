#include "ref/scene/gltf_export.h"

#include "ref/io/error.h"
#include "ref/scene/builtin/builtin_human.h"
#include "ref/scene/facs.h"
#include "ref/scene/gltf_loader.h"
#include "ref/scene/texture_file.h"
#include "tests/support/gltf_test_util.h"

#include <gtest/gtest.h>
#include <tiny_gltf.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>

namespace ohref::ref {
namespace {

using testutil::TempDir;

// A small scene touching every field the exporter writes: two skinned joints (one TRS, one
// matrix), a background node, one quad with a "jawOpen" morph target, a 4×4 texture, and an
// animation with LINEAR, STEP and CUBICSPLINE samplers.
Scene handMadeScene() {
    Scene s;
    s.source = "test:hand-made";

    Texture tex;
    tex.name = "checker";
    tex.image = raster::Image<raster::Rgba8>(4, 4);
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 4; ++x)
            tex.image(x, y) = {static_cast<std::uint8_t>(x * 60), static_cast<std::uint8_t>(y * 70),
                               static_cast<std::uint8_t>((x + y) * 31), static_cast<std::uint8_t>(255 - x * y * 10)};
    s.textures.push_back(tex);

    Material m;
    m.name = "skin";
    m.baseColorFactor = {0.9f, 0.7f, 0.6f, 1.0f};
    m.metallicFactor = 0.0f;
    m.roughnessFactor = 0.55f;
    m.emissiveFactor = {0.1f, 0.2f, 0.3f};
    m.emissiveStrength = 2.5f;
    m.baseColorTexture = {
        0, 0, Sampler{Wrap::ClampToEdge, Wrap::MirroredRepeat, Filter::Nearest, Filter::NearestMipmapLinear}, 1.0f};
    m.normalTexture = {0, 1, Sampler{}, 0.5f};
    // KHR_texture_transform with a texCoord override (TEXCOORD_1 over the textureInfo's 0).
    m.baseColorTexture.hasTransform = true;
    m.baseColorTexture.offset = {0.25f, -0.125f};
    m.baseColorTexture.rotation = 0.3f;
    m.baseColorTexture.transformScale = {1.5f, 0.7f};
    m.baseColorTexture.texCoord = 1;
    m.baseColorTexture.texCoordFallback = 0;
    // An identity transform written in the file is kept too.
    m.normalTexture.hasTransform = true;
    m.alphaMode = AlphaMode::Mask;
    m.alphaCutoff = 0.3f;
    m.doubleSided = true;
    m.sss = true;
    s.materials.push_back(m);

    Primitive p;
    p.positions = {{-0.5f, 0.0f, 0.1f}, {0.5f, 0.0f, 0.1f}, {0.5f, 1.7f, 0.1f}, {-0.5f, 1.7f, 0.1f}};
    p.normals.assign(4, glm::vec3(0, 0, 1));
    p.tangents = {{1, 0, 0, 1}, {1, 0, 0, 1}, {1, 0, 0, -1}, {1, 0, 0, 1}};
    p.uv0 = {{0, 1}, {1, 1}, {1, 0}, {0, 0}};
    p.uv1 = {{0.1f, 0.2f}, {0.3f, 0.4f}, {0.5f, 0.6f}, {0.7f, 0.8f}};
    p.colors = {{1, 0, 0, 1}, {0, 1, 0, 1}, {0, 0, 1, 0.5f}, {1, 1, 1, 1}};
    // Zero-weight slots with joints other than 0 (vertex 2 repeats joint 1): written as joint 0.
    p.joints = {{0, 1, 1, 0}, {0, 1, 0, 0}, {1, 1, 0, 0}, {1, 0, 0, 0}};
    p.weights = {{0.75f, 0.25f, 0, 0}, {0.5f, 0.5f, 0, 0}, {1, 0, 0, 0}, {1, 0, 0, 0}};
    p.indices = {0, 1, 2, 0, 2, 3};
    p.material = 0;
    MorphTarget jaw;
    jaw.positions = {{0, -0.01f, 0}, {0, -0.02f, 0}, {0, 0, 0}, {0, 0, 0.003f}};
    jaw.normals = {{0, 0.1f, 0}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
    jaw.tangents = {{0, 0, 0}, {0.01f, 0, 0}, {0, 0, 0}, {0, 0, 0}};
    p.targets.push_back(jaw);

    Mesh mesh;
    mesh.name = "face";
    mesh.primitives.push_back(p);
    mesh.targetNames = {"jawOpen"};
    mesh.weights = {0.25f};
    mesh.targetFacs = {facsIndex("jawOpen")};
    s.meshes.push_back(mesh);

    Node body;
    body.name = "body";
    body.mesh = 0;
    body.skin = 0;
    body.weights = {0.625f};  // node.weights, replacing the mesh's on this node
    Node hips;
    hips.name = "hips";
    hips.translation = {0.0f, 1.0f, 0.0f};
    hips.rotation = glm::normalize(glm::quat(0.9f, 0.1f, 0.2f, 0.3f));
    hips.scale = {1.0f, 1.5f, 1.0f};
    hips.children = {2};
    Node head;
    head.name = "head";
    head.parent = 1;
    glm::mat4 headMatrix(1.0f);
    headMatrix[3] = glm::vec4(0.0f, 0.6f, 0.05f, 1.0f);
    headMatrix[0][1] = 0.125f;
    head.matrix = headMatrix;
    Node backdrop;
    backdrop.name = "backdrop";
    backdrop.background = true;
    backdrop.translation = {0, 0, -3};
    s.nodes = {body, hips, head, backdrop};
    s.roots = {0, 1, 3};

    Skin skin;
    skin.name = "rig";
    skin.joints = {1, 2};
    glm::mat4 ib0(1.0f), ib1(1.0f);
    ib0[3] = glm::vec4(0, -1, 0, 1);
    ib1[3] = glm::vec4(0.01f, -1.6f, -0.05f, 1);
    skin.inverseBind = {ib0, ib1};
    skin.skeleton = 1;
    s.skins.push_back(skin);

    Animation anim;
    anim.name = "talk";
    anim.samplers.push_back({{0.0f, 0.5f, 1.0f}, {0, 1, 0, 0, 1.1f, 0, 0, 1, 0}, 3, Interpolation::Linear});
    anim.samplers.push_back({{0.0f, 1.0f}, {0, 0, 0, 1, 0, 0.38268343f, 0, 0.9238795f}, 4, Interpolation::Step});
    anim.samplers.push_back({{0.0f, 0.25f}, {0, 0, 0.5f, 0.25f, 1, 0}, 1, Interpolation::CubicSpline});
    anim.channels = {{0, 1, AnimPath::Translation}, {1, 1, AnimPath::Rotation}, {2, 0, AnimPath::Weights}};
    s.animations.push_back(anim);
    return s;
}

// The written file as tinygltf parses it, to check the JSON the validator reads.
// With `decodeImages` false the images' bytes are not decoded (a KTX2 is not stb_image's).
tinygltf::Model parseGlb(const std::string& path, bool decodeImages = true) {
    tinygltf::TinyGLTF reader;
    if (!decodeImages)
        reader.SetImageLoader([](tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*,
                             int, void*) { return true; },
                          nullptr);
    tinygltf::Model model;
    std::string err, warn;
    EXPECT_TRUE(reader.LoadBinaryFromFile(&model, &err, &warn, path)) << err;
    return model;
}

// An accessor's elements as stored (tightly packed, no sparse storage: what exportGlb writes).
template <class T>
std::vector<T> accessorData(const tinygltf::Model& m, int accessor) {
    const tinygltf::Accessor& a = m.accessors[static_cast<std::size_t>(accessor)];
    const tinygltf::BufferView& v = m.bufferViews[static_cast<std::size_t>(a.bufferView)];
    std::vector<T> out(a.count);
    std::memcpy(out.data(), m.buffers[0].data.data() + v.byteOffset + a.byteOffset, a.count * sizeof(T));
    return out;
}

// glTF 2.0 §3.7.2.1: every POSITION accessor, morph targets' included, has min and max, and
// they are the exact componentwise extremes of the floats written.
void expectExactPositionBounds(const tinygltf::Model& m, int accessor, const std::string& what) {
    SCOPED_TRACE(what);
    const tinygltf::Accessor& a = m.accessors[static_cast<std::size_t>(accessor)];
    ASSERT_EQ(a.minValues.size(), 3u);
    ASSERT_EQ(a.maxValues.size(), 3u);
    const std::vector<glm::vec3> v = accessorData<glm::vec3>(m, accessor);
    ASSERT_FALSE(v.empty());
    for (int k = 0; k < 3; ++k) {
        float lo = v[0][k], hi = v[0][k];
        for (const glm::vec3& p : v) {
            lo = std::min(lo, p[k]);
            hi = std::max(hi, p[k]);
        }
        EXPECT_EQ(a.minValues[static_cast<std::size_t>(k)], static_cast<double>(lo)) << "component " << k;
        EXPECT_EQ(a.maxValues[static_cast<std::size_t>(k)], static_cast<double>(hi)) << "component " << k;
    }
}

// Returns the number of morph targets with POSITION deltas.
int expectEveryPositionBounded(const tinygltf::Model& m) {
    int targets = 0;
    for (std::size_t i = 0; i < m.meshes.size(); ++i)
        for (std::size_t j = 0; j < m.meshes[i].primitives.size(); ++j) {
            const tinygltf::Primitive& p = m.meshes[i].primitives[j];
            const std::string where = "mesh " + std::to_string(i) + " primitive " + std::to_string(j);
            expectExactPositionBounds(m, p.attributes.at("POSITION"), where);
            for (std::size_t t = 0; t < p.targets.size(); ++t, ++targets)
                if (p.targets[t].count("POSITION"))
                    expectExactPositionBounds(m, p.targets[t].at("POSITION"), where + " target " + std::to_string(t));
        }
    return targets;
}

// ref/scene/gltf_export.h: loading the exported file gives the same scene bit for bit.
TEST(GltfExport, HandMadeSceneRoundTripsBitForBit) {
    TempDir dir;
    const Scene scene = handMadeScene();
    const std::string path = dir.file("scene.glb");
    exportGlb(scene, path);
    const LoadResult back = loadGltf(path);
    EXPECT_TRUE(back.warnings.empty()) << back.warnings[0];
    std::string diff;
    EXPECT_TRUE(sameGeometry(scene, back.scene, &diff)) << diff;
    // A few spot checks that do not rely on sameGeometry itself.
    const Primitive& p = back.scene.meshes[0].primitives[0];
    EXPECT_EQ(std::memcmp(p.positions.data(), scene.meshes[0].primitives[0].positions.data(), 4 * sizeof(glm::vec3)),
              0);
    EXPECT_EQ(back.scene.meshes[0].targetFacs, std::vector<int>{24});
    EXPECT_EQ(back.scene.textures[0].image(3, 2), scene.textures[0].image(3, 2));
    EXPECT_TRUE(back.scene.nodes[3].background);
    EXPECT_EQ(back.scene.materials[0].emissiveStrength, 2.5f);
    const TextureRef& base = back.scene.materials[0].baseColorTexture;
    EXPECT_EQ(base.rotation, 0.3f);
    EXPECT_EQ(base.transformScale, glm::vec2(1.5f, 0.7f));
    EXPECT_EQ(base.texCoord, 1);
    EXPECT_EQ(base.texCoordFallback, 0);
    EXPECT_TRUE(back.scene.materials[0].normalTexture.hasTransform);
}

// glTF 2.0 §3.7.3.3: unused joint slots (weight 0) are joint 0; the used ones are kept, and
// sameGeometry (which compares joints where the weight is not 0) still finds them equal.
TEST(GltfExport, ZeroWeightSlotsAreWrittenAsJointZero) {
    TempDir dir;
    const Scene scene = handMadeScene();
    const std::string path = dir.file("scene.glb");
    exportGlb(scene, path);
    const tinygltf::Model m = parseGlb(path);
    using Joints = std::array<std::uint16_t, 4>;
    const std::vector<Joints> written = accessorData<Joints>(m, m.meshes[0].primitives[0].attributes.at("JOINTS_0"));
    EXPECT_EQ(written, (std::vector<Joints>{{0, 1, 0, 0}, {0, 1, 0, 0}, {1, 0, 0, 0}, {1, 0, 0, 0}}));
    std::string diff;
    EXPECT_TRUE(sameGeometry(scene, loadGltf(path).scene, &diff)) << diff;
    // A joint with a weight is compared: vertex 0's second joint (weight 0.25) moved to 0.
    Scene moved = scene;
    moved.meshes[0].primitives[0].joints[0][1] = 0;
    EXPECT_FALSE(sameGeometry(scene, moved, &diff));
    EXPECT_EQ(diff, "mesh 0 primitive 0: joints: element 0 differs");
}

// Images are PNG files in bufferViews of the BIN chunk, not data URIs (the validator's
// DATA_URI_GLB): image.bufferView and mimeType, no uri; the bytes are a PNG of the texture's size.
TEST(GltfExport, ImagesAreBufferViewsOfTheBinChunk) {
    TempDir dir;
    const std::string path = dir.file("scene.glb");
    exportGlb(handMadeScene(), path);
    const tinygltf::Model m = parseGlb(path);
    ASSERT_EQ(m.images.size(), 1u);
    const tinygltf::Image& img = m.images[0];
    EXPECT_TRUE(img.uri.empty()) << img.uri.substr(0, 40);
    EXPECT_EQ(img.mimeType, "image/png");
    EXPECT_EQ(img.name, "checker");
    ASSERT_GE(img.bufferView, 0);
    const tinygltf::BufferView& v = m.bufferViews[static_cast<std::size_t>(img.bufferView)];
    EXPECT_EQ(v.target, 0);
    ASSERT_GE(v.byteLength, 24u);
    const unsigned char* png = m.buffers[0].data.data() + v.byteOffset;
    EXPECT_EQ(std::memcmp(png, "\x89PNG\r\n\x1a\n", 8), 0);
    EXPECT_EQ(std::memcmp(png + 12, "IHDR", 4), 0);
    EXPECT_EQ(png[19], 4);  // width, big-endian
    EXPECT_EQ(png[23], 4);  // height
    EXPECT_EQ(img.width, 4);
    EXPECT_EQ(img.height, 4);
}

// The morph target's POSITION deltas get min/max too: (0, -0.02, 0) and (0, 0, 0.003).
TEST(GltfExport, EveryPositionAccessorHasItsExactBounds) {
    TempDir dir;
    const std::string path = dir.file("scene.glb");
    exportGlb(handMadeScene(), path);
    const tinygltf::Model m = parseGlb(path);
    EXPECT_EQ(expectEveryPositionBounded(m), 1);
    const tinygltf::Accessor& delta = m.accessors[static_cast<std::size_t>(m.meshes[0].primitives[0].targets[0].at("POSITION"))];
    EXPECT_EQ(delta.minValues, (std::vector<double>{0.0, static_cast<double>(-0.02f), 0.0}));
    EXPECT_EQ(delta.maxValues, (std::vector<double>{0.0, 0.0, static_cast<double>(0.003f)}));
}

// sameGeometry counts KHR_texture_transform: a rotation one float ulp away differs.
TEST(GltfExport, SameGeometryComparesTextureTransforms) {
    const Scene a = handMadeScene();
    Scene b = a;
    b.materials[0].baseColorTexture.rotation = std::nextafter(0.3f, 1.0f);
    std::string diff;
    EXPECT_FALSE(sameGeometry(a, b, &diff));
    EXPECT_EQ(diff, "material 0: baseColorTexture transform rotation differs");
    b = a;
    b.materials[0].normalTexture.hasTransform = false;
    EXPECT_FALSE(sameGeometry(a, b, &diff));
    EXPECT_EQ(diff, "material 0: normalTexture KHR_texture_transform differs");
}

// sameGeometry names the first difference.
TEST(GltfExport, SameGeometryReportsTheFirstDifference) {
    const Scene a = handMadeScene();
    Scene b = a;
    b.meshes[0].primitives[0].normals[2].x = 1e-30f;
    std::string diff;
    EXPECT_FALSE(sameGeometry(a, b, &diff));
    EXPECT_EQ(diff, "mesh 0 primitive 0: normals: element 2 differs");
    b = a;
    b.animations[0].samplers[2].output[4] = 0.0f;
    EXPECT_FALSE(sameGeometry(a, b, &diff));
    EXPECT_EQ(diff, "animation 0: sampler 2: output: element 4 differs");
}

// The built-in human's 52 FACS targets each get bounds on their POSITION deltas.
TEST(GltfExport, BuiltinHumanPositionAccessorsHaveBounds) {
    TempDir dir;
    const std::string path = dir.file("human.glb");
    exportGlb(builtinHuman(), path);
    EXPECT_EQ(expectEveryPositionBounded(parseGlb(path)), 52);
}

// GlbExportOptions::ktx2: every slot's texture loads back as a KTX2 of the slot's format with its
// full mip chain, level 0 close to the scene's 8-bit image; the ORM texture, in two linear slots,
// is one image, and once it is also the emissive texture (sRGB) it becomes two.
TEST(GltfExport, Ktx2TexturesLoadBackInTheSlotsFormats) {
    TempDir dir;
    Scene scene = builtinHuman();
    ASSERT_EQ(scene.textures.size(), 4u);
    for (int pass = 0; pass < 2; ++pass) {
        SCOPED_TRACE(pass);
        if (pass == 1) scene.materials[0].emissiveTexture.texture = scene.materials[0].occlusionTexture.texture;
        const std::string path = dir.file("human_ktx2.glb");
        exportGlb(scene, path, GlbExportOptions{true});
        const tinygltf::Model model = parseGlb(path, false);
        ASSERT_EQ(model.images.size(), pass == 0 ? 4u : 5u);
        for (const tinygltf::Image& img : model.images) EXPECT_EQ(img.mimeType, "image/ktx2");
        for (const tinygltf::Texture& t : model.textures) {
            EXPECT_EQ(t.source, -1);
            EXPECT_EQ(t.extensions.count("KHR_texture_basisu"), 1u);
        }
        EXPECT_NE(std::find(model.extensionsUsed.begin(), model.extensionsUsed.end(), "KHR_texture_basisu"),
                  model.extensionsUsed.end());
        EXPECT_TRUE(model.extensionsRequired.empty());

        const LoadResult back = loadGltf(path);
        ASSERT_EQ(back.scene.materials.size(), scene.materials.size());
        // The file loads as the Scene compressSceneTextures makes, blocks included.
        Scene compressed = scene;
        compressSceneTextures(compressed);
        std::string diff;
        EXPECT_TRUE(sameGeometry(compressed, back.scene, &diff)) << diff;
        ASSERT_EQ(compressed.textures.size(), back.scene.textures.size());
        for (std::size_t i = 0; i < compressed.textures.size(); ++i) {
            ASSERT_TRUE(compressed.textures[i].compressed && back.scene.textures[i].compressed);
            EXPECT_EQ(compressed.textures[i].compressed->format, back.scene.textures[i].compressed->format);
            ASSERT_EQ(compressed.textures[i].compressed->levels.size(), back.scene.textures[i].compressed->levels.size());
            for (std::size_t l = 0; l < compressed.textures[i].compressed->levels.size(); ++l)
                EXPECT_EQ(compressed.textures[i].compressed->levels[l].blocks,
                          back.scene.textures[i].compressed->levels[l].blocks);
        }
        const auto expect = [&](const TextureRef& before, const TextureRef& after, const char* format) {
            if (!before.valid()) {
                EXPECT_FALSE(after.valid());
                return;
            }
            ASSERT_TRUE(after.valid());
            const Texture& src = scene.textures[before.texture];
            const Texture& t = back.scene.textures[after.texture];
            EXPECT_EQ(t.format, format);
            ASSERT_TRUE(t.levels);
            int chain = 1;
            while ((std::max(src.image.width, src.image.height) >> chain) > 0) ++chain;
            EXPECT_EQ(static_cast<int>(t.levels->levels.size()), chain);
            EXPECT_EQ(t.image.width, src.image.width);
            EXPECT_EQ(t.image.height, src.image.height);
            EXPECT_EQ(after.sampler, before.sampler);
            // Level 0 in 8 bits against the source: BC7 in all four channels, BC5 in R and G.
            double sq = 0;
            const bool bc5 = std::string(format) == "KTX2 BC5_UNORM";
            for (std::size_t i = 0; i < t.image.pixels.size(); ++i) {
                const raster::Rgba8 a = src.image.pixels[i], b = t.image.pixels[i];
                sq += (a.r - b.r) * (a.r - b.r) + (a.g - b.g) * (a.g - b.g);
                if (!bc5) sq += (a.b - b.b) * (a.b - b.b) + (a.a - b.a) * (a.a - b.a);
            }
            EXPECT_LT(std::sqrt(sq / ((bc5 ? 2.0 : 4.0) * t.image.pixels.size())), 4.0) << format;
        };
        for (std::size_t m = 0; m < scene.materials.size(); ++m) {
            const Material& a = scene.materials[m];
            const Material& b = back.scene.materials[m];
            expect(a.baseColorTexture, b.baseColorTexture, "KTX2 BC7_SRGB");
            expect(a.emissiveTexture, b.emissiveTexture, "KTX2 BC7_SRGB");
            expect(a.metallicRoughnessTexture, b.metallicRoughnessTexture, "KTX2 BC7_UNORM");
            expect(a.occlusionTexture, b.occlusionTexture, "KTX2 BC7_UNORM");
            expect(a.normalTexture, b.normalTexture, "KTX2 BC5_UNORM");
        }
        const Material& skin = back.scene.materials[0];
        EXPECT_EQ(skin.metallicRoughnessTexture.texture, skin.occlusionTexture.texture);
        if (pass == 1) EXPECT_NE(skin.emissiveTexture.texture, skin.occlusionTexture.texture);
    }
}

// docs/architecture.md §5: a failed export is an InputError and leaves no file behind.
TEST(GltfExport, MissingFolderIsAnInputErrorAndLeavesNoFile) {
    TempDir dir;
    const std::string path = (dir.path() / "no" / "such" / "scene.glb").string();
    try {
        exportGlb(handMadeScene(), path);
        ADD_FAILURE() << "expected an InputError";
    } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()).rfind(path + ": cannot write", 0), 0u) << e.what();
    }
    EXPECT_FALSE(std::filesystem::exists(path));
    EXPECT_FALSE(std::filesystem::exists(dir.path() / "no"));
}

// Real assets load, export and load back unchanged (textures re-encoded as PNG, losslessly).
TEST(GltfExportAssets, RealAssetsRoundTripBitForBit) {
    const std::string assets = OHREF_SHARED_DIR "/assets";
    if (!std::filesystem::exists(assets)) GTEST_SKIP() << "no assets at " << assets;
    TempDir dir;
    for (const char* name : {"facecap_arkit52/facecap_decoded.glb", "rpm_brunette_arkit52/brunette-t.glb",
                             "LeePerrySmith_head/LeePerrySmith.glb", "CesiumMan/CesiumMan.glb", "Fox/Fox.glb",
                             "RobotExpressive/RobotExpressive.glb", "SimpleSkin/SimpleSkin.gltf",
                             "morph_conformance/AnimatedMorphCube/glTF/AnimatedMorphCube.gltf",
                             "TextureTransformTest/TextureTransformTest.gltf"}) {
        SCOPED_TRACE(name);
        const LoadResult first = loadGltf(assets + "/" + name);
        const std::string path = dir.file("roundtrip.glb");
        exportGlb(first.scene, path);
        const LoadResult second = loadGltf(path);
        std::string diff;
        EXPECT_TRUE(sameGeometry(first.scene, second.scene, &diff)) << diff;
        expectEveryPositionBounded(parseGlb(path));
    }
}

}  // namespace
}  // namespace ohref::ref
