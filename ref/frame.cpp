#include "ref/frame.h"

#include "post/bloom.h"
#include "post/dof.h"
#include "post/fxaa.h"
#include "post/sss.h"
#include "post/tonemap.h"
#include "post/upscale.h"
#include "shading/forward.h"
#include "shading/lights.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <utility>

namespace ohref::ref {

namespace {

// Times one pass and records it under its kPasses name.
template <class F>
void timed(std::vector<PassTiming>& timings, std::string_view pass, F&& f) {
    const auto start = std::chrono::steady_clock::now();
    f();
    timings.push_back({std::string(pass), std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count()});
}

shading::WrapMode wrapMode(Wrap w) {
    switch (w) {
        case Wrap::ClampToEdge: return shading::WrapMode::ClampToEdge;
        case Wrap::MirroredRepeat: return shading::WrapMode::MirroredRepeat;
        default: return shading::WrapMode::Repeat;
    }
}

shading::SamplerState samplerState(const Sampler& s) {
    shading::SamplerState out;
    out.wrapS = wrapMode(s.wrapS);
    out.wrapT = wrapMode(s.wrapT);
    out.magLinear = s.magFilter != Filter::Nearest;
    switch (s.minFilter) {
        case Filter::Nearest: out.minFilter = shading::MinFilter::Nearest; break;
        case Filter::Linear: out.minFilter = shading::MinFilter::Linear; break;
        case Filter::NearestMipmapNearest: out.minFilter = shading::MinFilter::NearestMipmapNearest; break;
        case Filter::LinearMipmapNearest: out.minFilter = shading::MinFilter::LinearMipmapNearest; break;
        case Filter::NearestMipmapLinear: out.minFilter = shading::MinFilter::NearestMipmapLinear; break;
        case Filter::LinearMipmapLinear: out.minFilter = shading::MinFilter::LinearMipmapLinear; break;
    }
    return out;
}

// The frame's mipmapped textures: one per (scene texture, colour space) that a drawn material
// uses, built once per frame, in a fixed order.
class TextureSet {
  public:
    explicit TextureSet(const Scene& scene) : scene_(scene), built_(scene.textures.size() * 2) {}
    void require(const TextureRef& ref, bool srgb) {
        if (ref.valid()) wanted_.push_back(ref.texture * 2 + (srgb ? 1 : 0));
    }
    void build() {
        for (int key : wanted_)
            if (!built_[key]) built_[key] = std::make_unique<shading::Texture2D>(shading::makeTexture(scene_.textures[key / 2].image, key % 2));
    }
    shading::TextureBinding bind(const TextureRef& ref, bool srgb) const {
        shading::TextureBinding b;
        if (!ref.valid()) return b;
        b.texture = built_[ref.texture * 2 + (srgb ? 1 : 0)].get();
        b.sampler = samplerState(ref.sampler);
        b.texCoord = ref.texCoord == 1 ? 1 : 0;
        b.hasTransform = ref.hasTransform;
        if (ref.hasTransform) b.transform = shading::makeTextureTransform(ref.offset, ref.rotation, ref.transformScale);
        return b;
    }

  private:
    const Scene& scene_;
    std::vector<std::unique_ptr<shading::Texture2D>> built_;
    std::vector<int> wanted_;
};

void requireTextures(const Scene& scene, int material, TextureSet& set) {
    if (material < 0) return;
    const Material& m = scene.materials[material];
    set.require(m.baseColorTexture, true);
    set.require(m.metallicRoughnessTexture, false);
    set.require(m.normalTexture, false);
    set.require(m.occlusionTexture, false);
    set.require(m.emissiveTexture, true);
}

shading::SurfaceMaterial surfaceMaterial(const Scene& scene, int material, const TextureSet& textures) {
    shading::SurfaceMaterial s;  // glTF's default material: white, metallic 1, roughness 1
    if (material < 0) return s;
    const Material& m = scene.materials[material];
    s.baseColorFactor = m.baseColorFactor;
    s.metallic = m.metallicFactor;
    s.roughness = m.roughnessFactor;
    s.emissive = m.emissiveFactor * m.emissiveStrength;
    s.normalScale = m.normalTexture.scale;
    s.occlusionStrength = m.occlusionTexture.scale;
    s.baseColorTexture = textures.bind(m.baseColorTexture, true);
    s.metallicRoughnessTexture = textures.bind(m.metallicRoughnessTexture, false);
    s.normalTexture = textures.bind(m.normalTexture, false);
    s.occlusionTexture = textures.bind(m.occlusionTexture, false);
    s.emissiveTexture = textures.bind(m.emissiveTexture, true);
    // BLEND is drawn as MASK (the frame is opaque; docs/scene.md).
    s.alphaMask = m.alphaMode != AlphaMode::Opaque;
    s.alphaCutoff = m.alphaMode == AlphaMode::Blend ? 0.5f : m.alphaCutoff;
    s.sss = m.sss;
    s.doubleSided = m.doubleSided;
    return s;
}


template <class T>
raster::ImageView<const T> cview(const raster::Image<T>& image) {
    return image.view();
}

// 1 where DoF may blur: nothing drawn (the clear colour) or a mesh whose node or an ancestor is
// `extras.background` (PIPELINE.md step 6).
void backgroundMask(const Frame& frame, raster::Image<std::uint8_t>& mask) {
    const FrameBuffers& fb = frame.buffers;
    mask = raster::Image<std::uint8_t>(fb.visibility.width, fb.visibility.height);
    tbb::parallel_for(
        tbb::blocked_range<int>(0, fb.visibility.height, 16),
        [&](const tbb::blocked_range<int>& rows) {
            for (int y = rows.begin(); y != rows.end(); ++y)
                for (int x = 0; x < fb.visibility.width; ++x) {
                    const std::uint32_t id = fb.visibility.triangleAt(x, y);
                    bool background = id == raster::kNoTriangle;
                    if (!background) {
                        const DrawSource& src = frame.drawSources[fb.draws.triangles[id].draw];
                        background = frame.cpu.posed.meshes[src.posedMesh].background;
                    }
                    mask(x, y) = background ? 1 : 0;
                }
        },
        tbb::simple_partitioner());
}

std::array<shading::DirectionalLight, 3> lightRig(const Lighting& l) {
    return {shading::makeDirectionalLight(l.key.direction, l.key.color, l.key.intensity),
            shading::makeDirectionalLight(l.fill.direction, l.fill.color, l.fill.intensity),
            shading::makeDirectionalLight(l.rim.direction, l.rim.color, l.rim.intensity)};
}

}  // namespace

int qualityIndex(Quality q) { return q == Quality::High ? 0 : q == Quality::Medium ? 1 : 2; }

bool Frame::ran(std::string_view pass) const {
    for (const PassTiming& t : timings)
        if (t.pass == pass) return true;
    return false;
}

void internalSize(Quality q, int canvasWidth, int canvasHeight, int& width, int& height) {
    const bool half = q == Quality::Low;
    width = half ? std::max(1, canvasWidth / 2) : canvasWidth;
    height = half ? std::max(1, canvasHeight / 2) : canvasHeight;
}

Frame renderFrame(const Scene& scene, const Job& job, const shading::IblMaps* ibl) {
    Frame frame;
    FrameBuffers& fb = frame.buffers;
    internalSize(job.quality, job.width, job.height, frame.internalWidth, frame.internalHeight);
    const int width = frame.internalWidth, height = frame.internalHeight;

    timed(frame.timings, "cpu", [&] { frame.cpu = runCpuPhase(scene, job); });

    // Draw calls: every primitive of every mesh the CPU phase did not cull, in node order.
    TextureSet textures(scene);
    std::vector<raster::DrawCall> draws;
    for (std::size_t m = 0; m < frame.cpu.posed.meshes.size(); ++m) {
        const PosedMesh& mesh = frame.cpu.posed.meshes[m];
        if (mesh.culled) continue;
        for (std::size_t p = 0; p < mesh.primitives.size(); ++p) {
            const Primitive& prim = scene.meshes[mesh.mesh].primitives[p];
            requireTextures(scene, prim.material, textures);
            const bool doubleSided = prim.material >= 0 && scene.materials[prim.material].doubleSided;
            const bool masked = prim.material >= 0 && scene.materials[prim.material].alphaMode != AlphaMode::Opaque;
            draws.push_back({mesh.primitives[p].positions, prim.indices, doubleSided ? raster::CullMode::None : raster::CullMode::Back,
                             masked});
            frame.drawSources.push_back({static_cast<int>(m), static_cast<int>(p)});
        }
    }

    // The key light's shadow map; culled meshes are skipped by the shadow pass too.
    const int quality = qualityIndex(job.quality);
    timed(frame.timings, "shadow", [&] {
        // Nothing drawn: no shadow map (size 0); no pixel will look it up.
        const Aabb casters = shadowCasterBounds(frame.cpu.posed);
        if (casters.empty()) return;
        fb.shadowFit = shading::fitShadow(casters.min, casters.max, job.lighting.key.direction);
        // renderShadowMap draws without back-face culling (PIPELINE.md step 3) and without the
        // alpha test (no coverage test is given): masked texels cast shadows.
        fb.shadowMap = shading::renderShadowMap(draws, fb.shadowFit, shading::shadowMapSize(quality));
    });

    timed(frame.timings, "textures", [&] { textures.build(); });
    std::vector<shading::ForwardDraw> forwardDraws;
    for (const DrawSource& src : frame.drawSources) {
        const PosedPrimitive& posed = frame.cpu.posed.meshes[src.posedMesh].primitives[src.primitive];
        const Primitive& prim = scene.meshes[frame.cpu.posed.meshes[src.posedMesh].mesh].primitives[src.primitive];
        forwardDraws.push_back({posed.positions, posed.normals, posed.tangents, prim.uv0, prim.uv1, prim.indices,
                                surfaceMaterial(scene, prim.material, textures)});
    }

    timed(frame.timings, "raster", [&] {
        fb.draws = raster::assembleDraws(draws, frame.cpu.camera.viewProjection(), width, height);
        fb.visibility = raster::VisibilityBuffer(width, height);
        const shading::ForwardCoverage coverage{forwardDraws, &fb.draws, height};
        raster::rasterizeVisibility(fb.draws.triangles, fb.visibility, {&shading::alphaCovered, &coverage});
    });

    timed(frame.timings, "forward", [&] {
        fb.hdrColor = raster::Image<raster::Rgba16f>(width, height);
        fb.sssAccum = raster::Image<raster::Rgb16f>(width, height);
        fb.skinMask = raster::Image<std::uint8_t>(width, height);
        fb.viewDepth = raster::Image<float>(width, height);
        shading::ForwardParams params;
        params.cameraPosWorld = job.camera.position;
        params.view = frame.cpu.camera.view;
        params.lights = lightRig(job.lighting);
        params.clearColor = job.background;
        params.shadowMap = fb.shadowMap.size > 0 ? &fb.shadowMap : nullptr;
        params.shadow = {shading::pcfKernel(quality), fb.shadowFit.viewProjection()};
        params.ibl = ibl;
        shading::forwardPass(params, forwardDraws, fb.draws, fb.visibility,
                             {fb.hdrColor.view(), fb.sssAccum.view(), fb.skinMask.view(), fb.viewDepth.view()});
    });

    // PIPELINE.md steps 5–7; a pass the preset disables does not run (kPasses).
    const bool high = job.quality == Quality::High, low = job.quality == Quality::Low;
    const raster::Image<raster::Rgba16f>* hdr = &fb.hdrColor;
    if (!low) timed(frame.timings, "sss", [&] {
        post::SssParams p;
        p.taps = high ? 25 : 17;
        p.widthMetres = job.sss.widthMetres;
        p.strength = job.sss.strength;
        p.fovYDegrees = job.camera.fovYDegrees;
        fb.sssBlurred = raster::Image<raster::Rgb16f>(width, height);
        fb.hdrSss = raster::Image<raster::Rgba16f>(width, height);
        post::SssScratch scratch;
        post::sssBlur(p, cview(fb.sssAccum), cview(fb.skinMask), cview(fb.viewDepth), scratch, fb.sssBlurred.view());
        post::sssComposite(p, cview(*hdr), cview(fb.sssAccum), cview(fb.sssBlurred), cview(fb.skinMask), fb.hdrSss.view());
        hdr = &fb.hdrSss;
    });
    if (!low) timed(frame.timings, "bloom", [&] {
        fb.hdrBloom = raster::Image<raster::Rgba16f>(width, height);
        post::bloom(post::BloomParams{job.bloom.threshold, job.bloom.intensity, job.bloom.radius}, cview(*hdr), fb.bloom,
                    fb.hdrBloom.view());
        hdr = &fb.hdrBloom;
    });
    if (high && job.dof.enabled) timed(frame.timings, "dof", [&] {
        backgroundMask(frame, fb.backgroundMask);
        fb.hdrDof = raster::Image<raster::Rgba16f>(width, height);
        post::dof(post::DofParams{job.dof.focalDistance, job.dof.focalRange, job.dof.maxBlur}, job.camera.far, cview(*hdr),
                  cview(fb.backgroundMask), cview(fb.viewDepth), fb.hdrDof.view());
        hdr = &fb.hdrDof;
    });

    timed(frame.timings, "tonemap", [&] {
        fb.ldrTonemap = raster::Image<raster::Rgba8>(width, height);
        post::tonemap(post::TonemapParams{}, cview(*hdr), fb.ldrTonemap.view());
    });
    const raster::Image<raster::Rgba8>* ldr = &fb.ldrTonemap;
    if (!low) timed(frame.timings, "fxaa", [&] {
        post::FxaaParams p;
        p.preset = high ? post::FxaaPreset::P29 : post::FxaaPreset::P15;
        fb.ldrFxaa = raster::Image<raster::Rgba8>(width, height);
        post::fxaa(p, cview(fb.ldrTonemap), fb.ldrFxaa.view());
        ldr = &fb.ldrFxaa;
    });

    // PIPELINE.md step 7: to the canvas, bilinear when the internal resolution is lower; alpha 1.
    timed(frame.timings, "blit", [&] {
        fb.finalImage = raster::Image<raster::Rgba8>(job.width, job.height);
        post::upscaleBilinear(cview(*ldr), fb.finalImage.view(), /*opaque=*/true);
    });
    return frame;
}

}  // namespace ohref::ref
