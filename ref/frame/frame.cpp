#include "ref/frame/frame.h"

#include "post/bloom.h"
#include "post/dof.h"
#include "post/fxaa.h"
#include "post/sss.h"
#include "post/tonemap.h"
#include "post/upscale.h"
#include "ref/io/error.h"
#include "shading/forward.h"
#include "shading/lights.h"
#include "raster/parallel.h"

#include <tbb/blocked_range.h>
#include <tbb/partitioner.h>

#include <algorithm>
#include <chrono>
#include <cmath>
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

std::array<shading::DirectionalLight, 3> lightRig(const Lighting& l) {
    return {shading::makeDirectionalLight(l.key.direction, l.key.color, l.key.intensity),
            shading::makeDirectionalLight(l.fill.direction, l.fill.color, l.fill.intensity),
            shading::makeDirectionalLight(l.rim.direction, l.rim.color, l.rim.intensity)};
}


// ---- Buffers by name -------------------------------------------------------------------------

using ImageSlot = std::variant<std::monostate, raster::Image<raster::Rgba16f>*, raster::Image<raster::Rgb16f>*,
                               raster::Image<raster::Rgba8>*, raster::Image<float>*, raster::Image<std::uint8_t>*>;

// The frame's image of an image buffer; monostate for depth, triangle_id, shadow_depth,
// posed_vertices (held in other shapes) and unknown names.
ImageSlot imageSlot(FrameBuffers& fb, std::string_view name) {
    if (name == "hdr_color") return &fb.hdrColor;
    if (name == "sss_accum") return &fb.sssAccum;
    if (name == "skin_mask") return &fb.skinMask;
    if (name == "view_depth") return &fb.viewDepth;
    if (name == "sss_horizontal") return &fb.sssHorizontal;
    if (name == "sss_blurred") return &fb.sssBlurred;
    if (name == "hdr_sss") return &fb.hdrSss;
    if (name == "hdr_resolved") return &fb.hdrResolved;
    if (name == "view_depth_resolved") return &fb.viewDepthResolved;
    if (name == "bloom_bright") return &fb.bloom.bright;
    if (name == "bloom") return &fb.bloom.bloom;
    if (name == "hdr_bloom") return &fb.hdrBloom;
    if (name == "background_mask") return &fb.backgroundMask;
    if (name == "hdr_dof") return &fb.hdrDof;
    if (name == "ldr_tonemap") return &fb.ldrTonemap;
    if (name == "ldr_fxaa") return &fb.ldrFxaa;
    if (name == "final") return &fb.finalImage;
    for (int k = 0; k < 4; ++k) {
        if (name == "bloom_down_" + std::to_string(k + 1)) return &fb.bloom.down[k];
        if (name == "bloom_up_" + std::to_string(k + 1)) return &fb.bloom.up[k];
    }
    return {};
}

template <class T>
raster::Image<T>& imageNamed(FrameBuffers& fb, std::string_view name) {
    const ImageSlot slot = imageSlot(fb, name);
    raster::Image<T>* const* image = std::get_if<raster::Image<T>*>(&slot);
    OHREF_CHECK(image != nullptr, "a pass names an image buffer of its own type");
    return **image;
}

template <class T>
std::span<const std::byte> bytesOf(const raster::PixelVector<T>& v) {
    return std::as_bytes(std::span<const T>(v.data(), v.size()));
}

// ---- The passes ------------------------------------------------------------------------------

struct FrameContext {
    const Scene& scene;
    const Job& job;
    const shading::IblMaps* ibl;
    const GivenBuffers* given;
    Frame& frame;
    TextureSet textures;
    int quality = 0;  // qualityIndex
    bool drawsBuilt = false, texturesBuilt = false, forwardDrawsBuilt = false, assembled = false;
    std::vector<raster::DrawCall> draws;
    std::vector<shading::ForwardDraw> forwardDraws;
    raster::Image<raster::Rgb32f> sssDecoded;  // the SSS blur's float copy, shared by both directions

    FrameContext(const Scene& s, const Job& j, const shading::IblMaps* i, const GivenBuffers* g, Frame& f)
        : scene(s), job(j), ibl(i), given(g), frame(f), textures(s), quality(qualityIndex(j.quality)) {}
    bool isGiven(std::string_view name) const { return given && given->count(std::string(name)); }
    FrameBuffers& fb() { return frame.buffers; }
};

// Draw calls: every primitive of every mesh the CPU phase did not cull, in node order. Built
// once the posed meshes are final (after the CPU phase and a given posed_vertices).
void ensureDraws(FrameContext& c) {
    if (c.drawsBuilt) return;
    c.drawsBuilt = true;
    const Scene& scene = c.scene;
    for (std::size_t m = 0; m < c.frame.cpu.posed.meshes.size(); ++m) {
        const PosedMesh& mesh = c.frame.cpu.posed.meshes[m];
        if (mesh.culled) continue;
        for (std::size_t p = 0; p < mesh.primitives.size(); ++p) {
            const Primitive& prim = scene.meshes[mesh.mesh].primitives[p];
            requireTextures(scene, prim.material, c.textures);
            const bool doubleSided = prim.material >= 0 && scene.materials[prim.material].doubleSided;
            const bool masked = prim.material >= 0 && scene.materials[prim.material].alphaMode != AlphaMode::Opaque;
            c.draws.push_back({mesh.primitives[p].positions, prim.indices, doubleSided ? raster::CullMode::None : raster::CullMode::Back,
                               masked});
            c.frame.drawSources.push_back({static_cast<int>(m), static_cast<int>(p)});
        }
    }
}

// The mip chains the drawn materials use ("textures" in the timings) and the forward pass's
// view of each draw.
void ensureForwardDraws(FrameContext& c) {
    if (c.forwardDrawsBuilt) return;
    ensureDraws(c);
    timed(c.frame.timings, "textures", [&] { c.textures.build(); });
    c.forwardDrawsBuilt = true;
    for (const DrawSource& src : c.frame.drawSources) {
        const PosedMesh& mesh = c.frame.cpu.posed.meshes[src.posedMesh];
        const PosedPrimitive& posed = mesh.primitives[src.primitive];
        const Primitive& prim = c.scene.meshes[mesh.mesh].primitives[src.primitive];
        c.forwardDraws.push_back({posed.positions, posed.normals, posed.tangents, prim.uv0, prim.uv1, prim.indices,
                                  surfaceMaterial(c.scene, prim.material, c.textures)});
    }
}

// The rasterized triangle list that triangle_id indexes (the raster pass builds it; a pass that
// reads a given triangle_id builds it alone).
void ensureAssembled(FrameContext& c) {
    if (c.assembled) return;
    ensureDraws(c);
    c.assembled = true;
    c.fb().draws = raster::assembleDraws(c.draws, c.frame.cpu.camera.viewProjection(), c.frame.shadingWidth, c.frame.shadingHeight);
}

// A given triangle_id must name triangles of this frame.
void checkTriangleIds(FrameContext& c) {
    if (!c.isGiven("triangle_id")) return;
    const raster::VisibilityBuffer& vis = c.fb().visibility;
    const std::size_t count = c.fb().draws.triangles.size();
    for (std::size_t i = 0; i < vis.triangle.size(); ++i)
        if (vis.triangle[i] != raster::kNoTriangle && vis.triangle[i] >= count)
            throw InputError(c.given->at("triangle_id").source + ": triangle_id at pixel (" + std::to_string(i % vis.width) + ", " +
                             std::to_string(i / vis.width) + ") is " + std::to_string(vis.triangle[i]) + ", but the frame has " +
                             std::to_string(count) + " triangles (and " + std::to_string(raster::kNoTriangle) + " for none)");
}

// Given SSS inputs must give every skin pixel a positive, finite view depth (the blur divides by it).
void checkSkinDepths(FrameContext& c) {
    if (!c.isGiven("skin_mask") && !c.isGiven("view_depth")) return;
    const FrameBuffers& fb = c.fb();
    for (std::size_t i = 0; i < fb.skinMask.pixels.size(); ++i) {
        const float d = fb.viewDepth.pixels[i];
        if (fb.skinMask.pixels[i] != 0 && !(d > 0.0f && std::isfinite(d)))
            throw InputError("sss: skin pixel (" + std::to_string(i % fb.skinMask.width) + ", " + std::to_string(i / fb.skinMask.width) +
                             ") has view depth " + std::to_string(d) + "; skin_mask and view_depth must give every skin pixel a depth > 0");
    }
}

void ensureShadowFit(FrameContext& c) {
    const Aabb casters = shadowCasterBounds(c.frame.cpu.posed);
    if (!casters.empty()) c.fb().shadowFit = shading::fitShadow(casters.min, casters.max, c.job.lighting.key.direction);
}

post::SssParams sssParams(const Job& job) {
    post::SssParams p;
    p.taps = job.quality == Quality::High ? 25 : 17;
    p.widthMetres = job.sss.widthMetres;
    p.strength = job.sss.strength;
    p.fovYDegrees = job.camera.fovYDegrees;
    return p;
}

template <class T>
raster::Image<T>& fresh(raster::Image<T>& image, int width, int height) {
    image = raster::Image<T>(width, height);
    return image;
}

using RunFn = void (*)(FrameContext&, const PassDesc&);

void runSkinning(FrameContext& c, const PassDesc&) { c.frame.cpu = runCpuPhase(c.scene, c.job); }

void runShadow(FrameContext& c, const PassDesc&) {
    // Nothing drawn: no shadow map (size 0); no pixel will look it up. renderShadowMap draws
    // without back-face culling (PIPELINE.md step 3) and without the alpha test (no coverage
    // test is given): masked texels cast shadows.
    ensureShadowFit(c);
    if (shadowCasterBounds(c.frame.cpu.posed).empty()) return;
    c.fb().shadowMap = shading::renderShadowMap(c.draws, c.fb().shadowFit, shading::shadowMapSize(c.quality));
}

void runRaster(FrameContext& c, const PassDesc&) {
    FrameBuffers& fb = c.fb();
    ensureAssembled(c);
    fb.visibility = raster::VisibilityBuffer(c.frame.shadingWidth, c.frame.shadingHeight);
    const shading::ForwardCoverage coverage{c.forwardDraws, &fb.draws, c.frame.shadingHeight};
    raster::rasterizeVisibility(fb.draws.triangles, fb.visibility, {&shading::alphaCovered, &coverage});
}

void runForward(FrameContext& c, const PassDesc&) {
    FrameBuffers& fb = c.fb();
    ensureAssembled(c);
    checkTriangleIds(c);
    ensureShadowFit(c);  // the same fit the shadow pass used, also when shadow_depth is given
    const int width = c.frame.shadingWidth, height = c.frame.shadingHeight;
    shading::ForwardParams params;
    params.cameraPosWorld = c.job.camera.position;
    params.view = c.frame.cpu.camera.view;
    params.lights = lightRig(c.job.lighting);
    params.clearColor = c.job.background;
    params.shadowMap = fb.shadowMap.size > 0 ? &fb.shadowMap : nullptr;
    params.shadow = {shading::pcfKernel(c.quality), fb.shadowFit.viewProjection()};
    params.ibl = c.ibl;
    shading::forwardPass(params, c.forwardDraws, fb.draws, fb.visibility,
                         {fresh(fb.hdrColor, width, height).view(), fresh(fb.sssAccum, width, height).view(),
                          fresh(fb.skinMask, width, height).view(), fresh(fb.viewDepth, width, height).view()});
}

void runSssBlur(FrameContext& c, const PassDesc& d) {
    FrameBuffers& fb = c.fb();
    checkSkinDepths(c);
    const bool vertical = d.name == "sss_blur_v";
    const raster::Image<raster::Rgb16f>& in = imageNamed<raster::Rgb16f>(fb, d.inputs[0]);
    raster::Image<raster::Rgb16f>& out = fresh(imageNamed<raster::Rgb16f>(fb, d.outputs[0]), in.width, in.height);
    post::sssBlurPass(sssParams(c.job), vertical ? post::SssDirection::Vertical : post::SssDirection::Horizontal, in.view(),
                      cview(fb.skinMask), cview(fb.viewDepth), c.sssDecoded, out.view());
}

void runSssComposite(FrameContext& c, const PassDesc& d) {
    FrameBuffers& fb = c.fb();
    const raster::Image<raster::Rgba16f>& hdr = imageNamed<raster::Rgba16f>(fb, d.inputs[0]);
    post::sssComposite(sssParams(c.job), hdr.view(), cview(fb.sssAccum), cview(fb.sssBlurred), cview(fb.skinMask),
                       fresh(fb.hdrSss, hdr.width, hdr.height).view());
}

void runBloomBright(FrameContext& c, const PassDesc& d) {
    const raster::Image<raster::Rgba16f>& hdr = imageNamed<raster::Rgba16f>(c.fb(), d.inputs[0]);
    post::bloomBrightPass(c.job.bloom.threshold, hdr.view(), fresh(c.fb().bloom.bright, hdr.width, hdr.height).view());
}

// L_k = Down(L_{k−1}) at max(1, floor(size/2)) (ALGORITHMS.md §3.2).
void runBloomDown(FrameContext& c, const PassDesc& d) {
    const raster::Image<raster::Rgba16f>& above = imageNamed<raster::Rgba16f>(c.fb(), d.inputs[0]);
    raster::Image<raster::Rgba16f>& level = imageNamed<raster::Rgba16f>(c.fb(), d.outputs[0]);
    post::kawaseDown(above.view(), post::bloomOffset(c.job.bloom.radius),
                     fresh(level, post::bloomLevelSize(above.width), post::bloomLevelSize(above.height)).view());
}

// U4 = L4; U_k = Up(U_{k+1}) + L_k for k = 3, 2, 1.
void runBloomUp(FrameContext& c, const PassDesc& d) {
    FrameBuffers& fb = c.fb();
    raster::Image<raster::Rgba16f>& out = imageNamed<raster::Rgba16f>(fb, d.outputs[0]);
    if (d.inputs.size() == 1) {
        out = imageNamed<raster::Rgba16f>(fb, d.inputs[0]);
        return;
    }
    const raster::Image<raster::Rgba16f>& below = imageNamed<raster::Rgba16f>(fb, d.inputs[0]);
    const raster::Image<raster::Rgba16f>& level = imageNamed<raster::Rgba16f>(fb, d.inputs[1]);
    post::kawaseUpAdd(below.view(), post::bloomOffset(c.job.bloom.radius), level.view(), fresh(out, level.width, level.height).view());
}

// bloom = Up(U1) at the internal size.
void runBloomUpsample(FrameContext& c, const PassDesc&) {
    FrameBuffers& fb = c.fb();
    post::kawaseUp(cview(fb.bloom.up[0]), post::bloomOffset(c.job.bloom.radius),
                   fresh(fb.bloom.bloom, c.frame.internalWidth, c.frame.internalHeight).view());
}

void runBloomComposite(FrameContext& c, const PassDesc& d) {
    FrameBuffers& fb = c.fb();
    const raster::Image<raster::Rgba16f>& hdr = imageNamed<raster::Rgba16f>(fb, d.inputs[0]);
    post::bloomComposite(c.job.bloom.intensity, hdr.view(), cview(fb.bloom.bloom), fresh(fb.hdrBloom, hdr.width, hdr.height).view());
}

// 1 where DoF may blur: nothing drawn (the clear colour) or a mesh whose node or an ancestor is
// `extras.background` (PIPELINE.md step 6). At the internal size: supersampled, each pixel is
// classified by the centre sample of its K×K block (sample (⌊K/2⌋, ⌊K/2⌋)), as resolve's depth.
void runDofMask(FrameContext& c, const PassDesc&) {
    ensureAssembled(c);
    checkTriangleIds(c);
    FrameBuffers& fb = c.fb();
    const Frame& frame = c.frame;
    const int k = frame.supersample, centre = k / 2;
    raster::Image<std::uint8_t>& mask = fresh(fb.backgroundMask, frame.internalWidth, frame.internalHeight);
    ohref::parallelFor(
        tbb::blocked_range<int>(0, mask.height, 16),
        [&](const tbb::blocked_range<int>& rows) {
            for (int y = rows.begin(); y != rows.end(); ++y)
                for (int x = 0; x < mask.width; ++x) {
                    const std::uint32_t id = fb.visibility.triangleAt(x * k + centre, y * k + centre);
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

// Supersampled (output.supersample K > 1): the HDR's K×K blocks averaged in linear light, all
// four channels, summed in float32 in row-major sample order and divided by K², one fp16 store;
// the view depth of each block's centre sample (for DoF, which runs at the internal size).
void runResolve(FrameContext& c, const PassDesc& d) {
    FrameBuffers& fb = c.fb();
    const Frame& frame = c.frame;
    const int k = frame.supersample, centre = k / 2;
    const raster::Image<raster::Rgba16f>& hdr = imageNamed<raster::Rgba16f>(fb, d.inputs[0]);
    raster::Image<raster::Rgba16f>& out = fresh(fb.hdrResolved, frame.internalWidth, frame.internalHeight);
    raster::Image<float>& depth = fresh(fb.viewDepthResolved, frame.internalWidth, frame.internalHeight);
    const float inverseArea = 1.0f / static_cast<float>(k * k);
    ohref::parallelFor(
        tbb::blocked_range<int>(0, out.height, 4),
        [&](const tbb::blocked_range<int>& rows) {
            for (int y = rows.begin(); y != rows.end(); ++y)
                for (int x = 0; x < out.width; ++x) {
                    glm::vec4 sum(0.0f);
                    for (int j = 0; j < k; ++j)
                        for (int i = 0; i < k; ++i) {
                            const raster::Rgba16f& p = hdr(x * k + i, y * k + j);
                            sum += glm::vec4(p.r.toFloat(), p.g.toFloat(), p.b.toFloat(), p.a.toFloat());
                        }
                    const glm::vec4 mean = sum * inverseArea;
                    out(x, y) = {raster::Half::fromFloat(mean.r), raster::Half::fromFloat(mean.g), raster::Half::fromFloat(mean.b),
                                 raster::Half::fromFloat(mean.a)};
                    depth(x, y) = fb.viewDepth(x * k + centre, y * k + centre);
                }
        },
        tbb::simple_partitioner());
}

void runDof(FrameContext& c, const PassDesc& d) {
    FrameBuffers& fb = c.fb();
    const raster::Image<raster::Rgba16f>& hdr = imageNamed<raster::Rgba16f>(fb, d.inputs[0]);
    post::dof(post::DofParams{c.job.dof.focalDistance, c.job.dof.focalRange, c.job.dof.maxBlur}, c.job.camera.far, hdr.view(),
              cview(fb.backgroundMask), cview(imageNamed<float>(fb, d.inputs[1])), fresh(fb.hdrDof, hdr.width, hdr.height).view());
}

void runTonemap(FrameContext& c, const PassDesc& d) {
    const raster::Image<raster::Rgba16f>& hdr = imageNamed<raster::Rgba16f>(c.fb(), d.inputs[0]);
    post::tonemap(post::TonemapParams{}, hdr.view(), fresh(c.fb().ldrTonemap, hdr.width, hdr.height).view());
}

void runFxaa(FrameContext& c, const PassDesc&) {
    FrameBuffers& fb = c.fb();
    post::FxaaParams p;
    p.preset = c.job.quality == Quality::High ? post::FxaaPreset::P29 : post::FxaaPreset::P15;
    post::fxaa(p, cview(fb.ldrTonemap), fresh(fb.ldrFxaa, fb.ldrTonemap.width, fb.ldrTonemap.height).view());
}

// PIPELINE.md step 7: to the canvas, bilinear when the internal resolution is lower; alpha 1.
void runBlit(FrameContext& c, const PassDesc& d) {
    const raster::Image<raster::Rgba8>& ldr = imageNamed<raster::Rgba8>(c.fb(), d.inputs[0]);
    post::upscaleBilinear(ldr.view(), fresh(c.fb().finalImage, c.job.width, c.job.height).view(), /*opaque=*/true);
}

struct Step {
    PassDesc desc;
    RunFn run = nullptr;
    bool needsForwardDraws = false;  // textures and the forward pass's draws, built before the timer starts
};

// PIPELINE.md's passes for the job's preset (kPasses, split into the passes a backend renders
// one by one), each with the buffers it reads and writes. "hdr" is whichever HDR buffer the
// last pass wrote, as the engine's ping-pong buffers are.
std::vector<Step> frameSteps(const Job& job) {
    const bool high = job.quality == Quality::High, low = job.quality == Quality::Low;
    std::vector<Step> steps;
    const auto add = [&](std::string name, std::string group, std::vector<std::string> in, std::vector<std::string> out, RunFn run,
                         bool forwardDraws = false) {
        steps.push_back({{std::move(name), std::move(group), std::move(in), std::move(out)}, run, forwardDraws});
    };
    add("skinning", "cpu", {}, {"posed_vertices"}, runSkinning);
    add("shadow", "shadow", {"posed_vertices"}, {"shadow_depth"}, runShadow);
    add("raster", "raster", {"posed_vertices"}, {"depth", "triangle_id"}, runRaster, true);
    add("forward", "forward", {"posed_vertices", "triangle_id", "shadow_depth"}, {"hdr_color", "sss_accum", "skin_mask", "view_depth"},
        runForward, true);
    std::string hdr = "hdr_color";
    if (!low) {
        add("sss_blur_h", "sss", {"sss_accum", "skin_mask", "view_depth"}, {"sss_horizontal"}, runSssBlur);
        add("sss_blur_v", "sss", {"sss_horizontal", "skin_mask", "view_depth"}, {"sss_blurred"}, runSssBlur);
        add("sss_composite", "sss", {hdr, "sss_accum", "sss_blurred", "skin_mask"}, {"hdr_sss"}, runSssComposite);
        hdr = "hdr_sss";
    }
    // Supersampled: down to the internal size before the post stack.
    const bool supersampled = job.supersample > 1;
    std::string viewDepth = "view_depth";
    if (supersampled) {
        add("resolve", "resolve", {hdr, "view_depth"}, {"hdr_resolved", "view_depth_resolved"}, runResolve);
        hdr = "hdr_resolved";
        viewDepth = "view_depth_resolved";
    }
    if (!low) {
        add("bloom_bright", "bloom", {hdr}, {"bloom_bright"}, runBloomBright);
        std::string above = "bloom_bright";
        for (int k = 1; k <= 4; ++k) {
            const std::string level = "bloom_down_" + std::to_string(k);
            add(level, "bloom", {above}, {level}, runBloomDown);
            above = level;
        }
        add("bloom_up_4", "bloom", {"bloom_down_4"}, {"bloom_up_4"}, runBloomUp);
        for (int k = 3; k >= 1; --k) {
            const std::string up = "bloom_up_" + std::to_string(k);
            add(up, "bloom", {"bloom_up_" + std::to_string(k + 1), "bloom_down_" + std::to_string(k)}, {up}, runBloomUp);
        }
        add("bloom_upsample", "bloom", {"bloom_up_1"}, {"bloom"}, runBloomUpsample);
        add("bloom_composite", "bloom", {hdr, "bloom"}, {"hdr_bloom"}, runBloomComposite);
        hdr = "hdr_bloom";
    }
    if (high && job.dof.enabled) {
        add("dof_mask", "dof", {"posed_vertices", "triangle_id"}, {"background_mask"}, runDofMask);
        add("dof", "dof", {hdr, viewDepth, "background_mask"}, {"hdr_dof"}, runDof);
        hdr = "hdr_dof";
    }
    add("tonemap", "tonemap", {hdr}, {"ldr_tonemap"}, runTonemap);
    std::string ldr = "ldr_tonemap";
    if (!low && !supersampled) {  // a supersampled image needs no post-process anti-aliasing
        add("fxaa", "fxaa", {ldr}, {"ldr_fxaa"}, runFxaa);
        ldr = "ldr_fxaa";
    }
    add("blit", "blit", {ldr}, {"final"}, runBlit);
    return steps;
}

// Puts a given buffer into the frame.
void install(FrameContext& c, const std::string& name, const GivenBuffer& given) {
    FrameBuffers& fb = c.fb();
    if (name == "posed_vertices") {
        c.frame.cpu.culledMeshes =
            installPosedVertices(std::get<PosedVertexFile>(given.data), given.source, c.frame.cpu.posed, c.frame.cpu.camera);
        return;
    }
    if (name == "shadow_depth" || name == "depth" || name == "triangle_id") {
        const auto& codes = std::get<raster::Image<std::uint32_t>>(given.data);
        if (name == "shadow_depth") {
            fb.shadowMap.size = codes.width;
            fb.shadowMap.depth = codes.pixels;
            return;
        }
        raster::VisibilityBuffer& vis = fb.visibility;
        vis.width = codes.width;
        vis.height = codes.height;
        (name == "depth" ? vis.depth : vis.triangle) = codes.pixels;
        return;
    }
    std::visit(
        [&](auto image) {
            if constexpr (std::is_same_v<decltype(image), std::monostate>) {
                OHREF_CHECK(false, "a given buffer has a name of the frame");
            } else {
                *image = std::get<std::remove_pointer_t<decltype(image)>>(given.data);
            }
        },
        imageSlot(fb, name));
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

std::string_view formatName(BufferFormat format) {
    switch (format) {
        case BufferFormat::Rgba16f: return "RGBA16F";
        case BufferFormat::Rgb16f: return "RGB16F";
        case BufferFormat::R32f: return "R32F";
        case BufferFormat::Mask8: return "R8 mask (0/1)";
        case BufferFormat::Depth24: return "DEPTH_COMPONENT24";
        case BufferFormat::R32ui: return "R32UI";
        case BufferFormat::Rgba8: return "RGBA8";
        case BufferFormat::Vertices: return "posed vertices";
    }
    return "?";
}

std::vector<BufferDesc> frameBufferDescs(const Job& job) {
    int w = 0, h = 0;
    internalSize(job.quality, job.width, job.height, w, h);
    const int shadow = shading::shadowMapSize(qualityIndex(job.quality));
    std::vector<BufferDesc> out;
    const auto add = [&](std::string name, BufferFormat f, int width, int height, std::string part) {
        out.push_back({std::move(name), f, width, height, std::move(part)});
    };
    using F = BufferFormat;
    // Supersampled, the raster, forward and SSS buffers are K× the internal size, in a part of their own.
    const int k = job.supersample, sw = w * k, sh = h * k;
    const std::string shaded = k > 1 ? "supersampled" : "frame";
    add("posed_vertices", F::Vertices, 0, 0, "");
    add("shadow_depth", F::Depth24, shadow, shadow, "shadow");
    add("depth", F::Depth24, sw, sh, shaded);
    add("triangle_id", F::R32ui, sw, sh, shaded);
    add("hdr_color", F::Rgba16f, sw, sh, shaded);
    add("sss_accum", F::Rgb16f, sw, sh, shaded);
    add("skin_mask", F::Mask8, sw, sh, shaded);
    add("view_depth", F::R32f, sw, sh, shaded);
    add("sss_horizontal", F::Rgb16f, sw, sh, shaded);
    add("sss_blurred", F::Rgb16f, sw, sh, shaded);
    add("hdr_sss", F::Rgba16f, sw, sh, shaded);
    add("hdr_resolved", F::Rgba16f, w, h, "frame");
    add("view_depth_resolved", F::R32f, w, h, "frame");
    add("bloom_bright", F::Rgba16f, w, h, "frame");
    std::array<std::pair<int, int>, 4> level;
    for (int k = 0, lw = w, lh = h; k < 4; ++k) {
        lw = post::bloomLevelSize(lw), lh = post::bloomLevelSize(lh);
        level[k] = {lw, lh};
        add("bloom_down_" + std::to_string(k + 1), F::Rgba16f, lw, lh, "bloom_" + std::to_string(k + 1));
    }
    for (int k = 3; k >= 0; --k)
        add("bloom_up_" + std::to_string(k + 1), F::Rgba16f, level[k].first, level[k].second, "bloom_" + std::to_string(k + 1));
    add("bloom", F::Rgba16f, w, h, "frame");
    add("hdr_bloom", F::Rgba16f, w, h, "frame");
    add("background_mask", F::Mask8, w, h, "frame");
    add("hdr_dof", F::Rgba16f, w, h, "frame");
    add("ldr_tonemap", F::Rgba8, w, h, "frame");
    add("ldr_fxaa", F::Rgba8, w, h, "frame");
    add("final", F::Rgba8, job.width, job.height, job.width == w && job.height == h ? "frame" : "canvas");
    return out;
}

const BufferDesc* findBuffer(const std::vector<BufferDesc>& buffers, std::string_view name) {
    for (const BufferDesc& b : buffers)
        if (b.name == name) return &b;
    return nullptr;
}

std::vector<PassDesc> framePasses(const Job& job) {
    std::vector<PassDesc> out;
    for (Step& s : frameSteps(job)) out.push_back(std::move(s.desc));
    return out;
}

int findPass(const std::vector<PassDesc>& passes, std::string_view name) {
    for (std::size_t i = 0; i < passes.size(); ++i)
        if (passes[i].name == name) return static_cast<int>(i);
    for (std::size_t i = 0; i < passes.size(); ++i)
        if (passes[i].group == name) return static_cast<int>(i);
    return -1;
}

int passRangeEnd(const std::vector<PassDesc>& passes, std::string_view name) {
    const int first = findPass(passes, name);
    if (first < 0) return -1;
    if (passes[first].name == name) return first + 1;
    int end = first;
    while (end < static_cast<int>(passes.size()) && passes[end].group == name) ++end;
    return end;
}

std::vector<int> passesToRun(const std::vector<PassDesc>& passes, int first, int last, const std::set<std::string>& given) {
    const int n = static_cast<int>(passes.size());
    if (last < 0 || last > n) last = n;
    std::vector<bool> run(passes.size(), false);
    std::set<std::string> needed, produced;
    for (int i = first; i < last; ++i) {
        run[i] = true;
        for (const std::string& b : passes[i].inputs)
            if (!produced.count(b) && !given.count(b)) needed.insert(b);
        produced.insert(passes[i].outputs.begin(), passes[i].outputs.end());
    }
    for (int i = first - 1; i >= 0; --i) {
        bool writesNeeded = false;
        for (const std::string& b : passes[i].outputs) writesNeeded = writesNeeded || needed.erase(b) > 0;
        if (!writesNeeded) continue;
        run[i] = true;
        for (const std::string& b : passes[i].inputs)
            if (!given.count(b)) needed.insert(b);
    }
    run[0] = true;  // the CPU phase: camera, culling, the posed meshes
    std::vector<int> order;
    for (int i = 0; i < n; ++i)
        if (run[i]) order.push_back(i);
    return order;
}

Frame runFrame(const Scene& scene, const Job& job, const shading::IblMaps* ibl, const FrameRequest& request) {
    Frame frame;
    internalSize(job.quality, job.width, job.height, frame.internalWidth, frame.internalHeight);
    frame.supersample = job.supersample;
    frame.shadingWidth = frame.internalWidth * job.supersample;
    frame.shadingHeight = frame.internalHeight * job.supersample;
    FrameContext c(scene, job, ibl, request.given, frame);
    const std::vector<Step> steps = frameSteps(job);
    std::set<std::string> givenNames;
    if (request.given)
        for (const auto& [name, buffer] : *request.given) givenNames.insert(name);
    std::vector<PassDesc> descs;
    for (const Step& s : steps) descs.push_back(s.desc);

    // Given buffers go in first (posed_vertices once the CPU phase has made the meshes) and
    // again after any pass that writes them as a by-product.
    const auto installOutputs = [&](const std::vector<std::string>& names, bool all) {
        if (!request.given) return;
        for (const auto& [name, buffer] : *request.given)
            if (all ? name != "posed_vertices" : std::find(names.begin(), names.end(), name) != names.end()) install(c, name, buffer);
    };
    installOutputs({}, true);
    int ordinal = 0;
    for (int i : passesToRun(descs, request.first, request.last, givenNames)) {
        const Step& step = steps[i];
        if (request.onPass) request.onPass(ordinal++);
        if (step.needsForwardDraws) ensureForwardDraws(c);
        if (step.run != runSkinning) ensureDraws(c);
        const auto start = std::chrono::steady_clock::now();
        step.run(c, step.desc);
        const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
        if (!frame.timings.empty() && frame.timings.back().pass == step.desc.group)
            frame.timings.back().ms += ms;
        else
            frame.timings.push_back({step.desc.group, ms});
        frame.passesRun.push_back(step.desc.name);
        installOutputs(step.desc.outputs, false);
    }
    return frame;
}

Frame renderFrame(const Scene& scene, const Job& job, const shading::IblMaps* ibl) { return runFrame(scene, job, ibl, {}); }

std::span<const std::byte> frameBufferBytes(const Frame& frame, std::string_view name) {
    FrameBuffers& fb = const_cast<FrameBuffers&>(frame.buffers);
    if (name == "depth") return bytesOf(fb.visibility.depth);
    if (name == "triangle_id") return bytesOf(fb.visibility.triangle);
    if (name == "shadow_depth") return bytesOf(fb.shadowMap.depth);
    return std::visit(
        [](auto image) -> std::span<const std::byte> {
            if constexpr (std::is_same_v<decltype(image), std::monostate>) {
                return {};
            } else {
                return bytesOf(image->pixels);
            }
        },
        imageSlot(fb, name));
}

}  // namespace ohref::ref
