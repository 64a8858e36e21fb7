#include "backends/gles/webgl_export.h"

#include "backends/gles/draw_data.h"
#include "post/bloom.h"
#include "post/dof.h"
#include "post/fxaa.h"
#include "post/sss.h"
#include "ref/frame/frame.h"
#include "ref/frame/ibl_cache.h"
#include "ref/frame/pass_table.h"
#include "ref/io/error.h"
#include "ref/pose/cpu_phase.h"
#include "ref/pose/skinning.h"
#include "ref/scene/environment.h"
#include "ref/scene/texture_file.h"
#include "shading/shadow.h"
#include "shading/texture.h"

#include <glm/gtc/type_ptr.hpp>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>

namespace ohref::gles {

namespace {

using nlohmann::json;

// data.bin as it grows; every array starts at a multiple of 4 bytes (typed-array views).
class Blob {
  public:
    template <class T>
    json add(const T* data, std::size_t count) {
        const std::size_t offset = bytes_.size();
        const auto* p = reinterpret_cast<const char*>(data);
        bytes_.insert(bytes_.end(), p, p + count * sizeof(T));
        while (bytes_.size() % 4) bytes_.push_back(0);
        return {{"offset", offset}, {"bytes", count * sizeof(T)}};
    }
    template <class T>
    json add(const std::vector<T>& v) {
        return add(v.data(), v.size());
    }
    const std::vector<char>& bytes() const { return bytes_; }

  private:
    std::vector<char> bytes_;
};

json matrix(const glm::mat4& m) {  // column-major, as uniformMatrix4fv takes it
    const float* p = glm::value_ptr(m);
    return std::vector<float>(p, p + 16);
}
json vec(const glm::vec3& v) { return {v.x, v.y, v.z}; }
json vec(const glm::vec4& v) { return {v.x, v.y, v.z, v.w}; }

json texels(Blob& blob, const TexelData& t) { return {{"width", t.width}, {"height", t.height}, {"data", blob.add(t.rgba)}}; }

// A texture of the manifest: (character, scene texture, sRGB).
struct TextureKey {
    int character = 0, texture = -1;
    bool srgb = false;
};

json drawJson(Blob& blob, const DrawData& d, const std::vector<std::size_t>& textureBase, std::vector<int>& textureIndex,
              std::vector<TextureKey>& textures) {
    const MaterialFactors m = materialFactors(d);
    json slots = json::array();
    for (const SlotData& s : d.slots) {
        int texture = -1;
        if (s.texture >= 0) {
            int& index = textureIndex[textureBase[static_cast<std::size_t>(d.character)] + static_cast<std::size_t>(s.texture) * 2 +
                                      (s.srgb ? 1 : 0)];
            if (index < 0) {
                index = static_cast<int>(textures.size());
                textures.push_back({d.character, s.texture, s.srgb});
            }
            texture = index;
        }
        slots.push_back({{"texture", texture},
                         {"wrapS", static_cast<int>(s.sampler.wrapS)},
                         {"wrapT", static_cast<int>(s.sampler.wrapT)},
                         {"magFilter", static_cast<int>(s.sampler.magFilter)},
                         {"minFilter", static_cast<int>(s.sampler.minFilter)},
                         {"texCoord", s.texCoord},
                         {"transform", vec(s.transform)},
                         {"transformScale", {s.transformScale.x, s.transformScale.y}}});
    }
    json out = {{"firstTriangle", d.firstTriangle},
                {"triangles", d.triangles},
                {"vertices", d.vertices},
                {"primitiveVertices", d.primitiveVertices},
                {"indexed", d.indexed},
                {"doubleSided", d.doubleSided},
                {"alphaMask", d.alphaMask},
                {"alphaCutoff", d.alphaCutoff},
                {"sss", d.sss},
                {"background", d.background},
                {"flat", d.flat},
                {"morphCount", d.morphCount},
                {"morphWeights", d.morphWeights},
                {"morphTargets", d.morphTargets},
                {"morphChannels", d.morphChannels},
                {"morphFirst", d.morphFirst},
                {"material",
                 {{"baseColorFactor", vec(m.baseColor)},
                  {"metallic", m.metallic},
                  {"roughness", m.roughness},
                  {"emissive", vec(m.emissive)},
                  {"normalScale", m.normalScale},
                  {"occlusionStrength", m.occlusionStrength}}},
                {"slots", slots},
                {"bind", blob.add(d.bind)},
                {"uvs", blob.add(d.uvs)},
                {"palette", texels(blob, d.palette)},
                {"morphs", texels(blob, d.morphs)}};
    if (d.indexed) out["indices"] = blob.add(d.indices);
    if (d.flat) out["corners"] = texels(blob, d.corners);
    return out;
}

// ohref's decoded mip chain (shading/texture.h), every level float32 RGBA, row 0 first (GL's t = v).
json textureJson(Blob& blob, const ref::Scene& scene, int texture, bool srgb) {
    const shading::Texture2D tex = ref::referenceLevels(scene.textures[texture], srgb);
    json levels = json::array();
    for (const raster::Image<raster::Rgba32f>& level : tex.levels)
        levels.push_back({{"width", level.width}, {"height", level.height}, {"data", blob.add(&level.pixels[0].r, level.pixels.size() * 4)}});
    return {{"levels", levels}};
}

json cubeJson(Blob& blob, const shading::CubeMap& cube) {
    json faces = json::array();
    for (int f = 0; f < 6; ++f) {
        json levels = json::array();
        for (int l = 0; l < cube.levels; ++l) {
            const raster::Image<raster::Rgb32f>& level = cube.faces[f][l];
            levels.push_back({{"size", level.width}, {"data", blob.add(&level.pixels[0].r, level.pixels.size() * 3)}});
        }
        faces.push_back(levels);
    }
    return {{"size", cube.size}, {"levels", cube.levels}, {"faces", faces}};
}

json passesJson(const ref::Job& job, const ref::CpuPhase& cpu, int w, int h) {
    const int quality = ref::qualityIndex(job.quality);
    const bool high = job.quality == ref::Quality::High;
    ref::Job internal = job;  // this port does not supersample (as ohref-gles)
    internal.supersample = 1;
    const LightUniforms lights = lightUniforms(job);
    json out;
    out["runs"] = {{"sss", ref::groupRuns(ref::GroupId::Sss, internal)},
                   {"bloom", ref::groupRuns(ref::GroupId::Bloom, internal)},
                   {"dof", ref::groupRuns(ref::GroupId::Dof, internal)},
                   {"fxaa", ref::groupRuns(ref::GroupId::Fxaa, internal)}};
    out["forward"] = {{"cameraPosWorld", vec(job.camera.position)},
                      {"view", matrix(cpu.camera.view)},
                      {"toLight", lights.toLight},
                      {"radiance", lights.radiance},
                      {"pcfKernel", static_cast<int>(shading::pcfKernel(quality))}};
    const ref::Aabb casters = ref::shadowCasterBounds(cpu.posed);
    if (!casters.empty()) {
        const shading::ShadowFit fit = shading::fitShadow(casters.min, casters.max, job.lighting.key.direction);
        out["shadow"] = {{"size", shading::shadowMapSize(quality)}, {"viewProjection", matrix(fit.viewProjection())}};
        out["forward"]["lightViewProjection"] = matrix(fit.viewProjection());
    } else {
        out["shadow"] = nullptr;  // nothing casts: no shadow pass, u_hasShadow 0
        out["forward"]["lightViewProjection"] = matrix(shading::ShadowFit{}.viewProjection());
    }
    std::vector<float> kernel;
    for (const glm::vec4& k : post::sssKernel(high ? 25 : 17)) kernel.insert(kernel.end(), {k.x, k.y, k.z, k.w});
    out["sss"] = {{"kernel", kernel},
                  {"taps", kernel.size() / 4},
                  {"width", job.sss.widthMetres},
                  {"d2pw", post::sssDistanceToProjectionWindow(job.camera.fovYDegrees)},
                  {"strength", job.sss.strength}};
    json levels = json::array();
    int lw = w, lh = h;
    for (int k = 0; k < post::kBloomLevels; ++k) {
        lw = post::bloomLevelSize(lw);
        lh = post::bloomLevelSize(lh);
        levels.push_back({lw, lh});
    }
    out["bloom"] = {{"offset", post::bloomOffset(job.bloom.radius)},
                    {"threshold", job.bloom.threshold},
                    {"intensity", job.bloom.intensity},
                    {"levels", levels}};
    out["dof"] = {{"spiral", dofSpiral()},
                  {"focalDistance", job.dof.focalDistance},
                  {"focalRange", job.dof.focalRange},
                  {"maxBlur", job.dof.maxBlur},
                  {"clearDepth", job.camera.far}};
    const post::FxaaParams defaults;
    out["fxaa"] = {{"steps", high ? 12 : 8},
                   {"step", fxaaSteps(high)},
                   {"subpix", defaults.subpix},
                   {"edgeThreshold", defaults.edgeThreshold},
                   {"edgeThresholdMin", defaults.edgeThresholdMin}};
    return out;
}

void writeFile(const std::filesystem::path& path, const char* data, std::size_t bytes) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(data, static_cast<std::streamsize>(bytes));
    out.close();
    if (!out) throw InputError(path.string() + ": cannot write");
}

}  // namespace

void exportWebgl(std::span<const ref::Scene> scenes, const ref::Job& job, const std::string& dir, bool idsMode) {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) throw InputError(dir + ": cannot create: " + ec.message());
    const ref::CpuPhase cpu = ref::runCpuPhase(scenes, job);
    int w = 0, h = 0;
    ref::internalSize(job.quality, job.width, job.height, w, h);
    Blob blob;
    json manifest;
    manifest["format"] = "ohref-webgl 1";
    manifest["mode"] = idsMode ? "ids" : "frame";
    manifest["job"] = job.path;
    manifest["width"] = job.width;
    manifest["height"] = job.height;
    manifest["internalWidth"] = w;
    manifest["internalHeight"] = h;
    manifest["quality"] = ref::qualityIndex(job.quality);
    manifest["background"] = vec(job.background);
    manifest["viewProjection"] = matrix(cpu.camera.viewProjection());
    std::vector<std::size_t> textureBase;
    std::size_t textureSlots = 0;
    for (const ref::Scene& scene : scenes) {
        textureBase.push_back(textureSlots);
        textureSlots += scene.textures.size() * 2;
    }
    std::vector<int> textureIndex(textureSlots, -1);
    std::vector<TextureKey> textures;
    json draws = json::array();
    for (const DrawData& d : buildDraws(scenes, cpu, job, idsMode))
        draws.push_back(drawJson(blob, d, textureBase, textureIndex, textures));
    manifest["draws"] = draws;
    json tex = json::array();
    for (const TextureKey& t : textures)
        tex.push_back(textureJson(blob, scenes[static_cast<std::size_t>(t.character)], t.texture, t.srgb));
    manifest["textures"] = tex;
    if (!idsMode) {
        const json passes = passesJson(job, cpu, w, h);
        for (auto it = passes.begin(); it != passes.end(); ++it) manifest[it.key()] = it.value();
        const ref::EnvironmentImage env = ref::loadEnvironment(job.environment);
        const std::shared_ptr<const shading::IblMaps> maps = ref::iblForEnvironment(job.environment, env).maps;
        const raster::Image<shading::Rg32f>& lut = maps->brdfLut;
        manifest["ibl"] = {{"irradiance", cubeJson(blob, maps->irradiance)},
                           {"prefiltered", cubeJson(blob, maps->prefiltered)},
                           {"brdfLut", {{"width", lut.width}, {"height", lut.height},
                                        {"data", blob.add(&lut.pixels[0].r, lut.pixels.size() * 2)}}}};
    }
    const std::filesystem::path folder(dir);
    writeFile(folder / "data.bin", blob.bytes().data(), blob.bytes().size());
    const std::string text = manifest.dump(1);
    writeFile(folder / "manifest.json", text.data(), text.size());
}

}  // namespace ohref::gles
