#include "ref/frame/frame_passes.h"

#include "post/bloom.h"
#include "post/dof.h"
#include "post/dof_mask.h"
#include "post/fxaa.h"
#include "post/resolve.h"
#include "post/sss.h"
#include "post/tonemap.h"
#include "post/upscale.h"
#include "ref/io/error.h"
#include "shading/lights.h"

#include <chrono>
#include <cmath>

namespace ohref::ref {

namespace {

template <class T>
raster::ImageView<const T> cview(const raster::Image<T>& image) {
    return image.view();
}

// A pass's output image, cleared to T{}: the recycled frame's image of that buffer when it has the
// size (FrameScratch::recycle), else a new one.
template <class T>
raster::Image<T>& fresh(raster::Image<T>& image, raster::Image<T>& spare, int width, int height) {
    if (spare.width == width && spare.height == height && !spare.empty()) {
        image = std::move(spare);
        spare = {};
        raster::parallelFill(image.pixels.data(), image.pixels.size(), T{});
    } else {
        image = raster::Image<T>(width, height);
    }
    return image;
}

template <class T>
raster::Image<T>& fresh(FrameContext& c, raster::Image<T> FrameBuffers::*buffer, int width, int height) {
    return fresh(c.fb().*buffer, c.scratch.spare.*buffer, width, height);
}

std::array<shading::DirectionalLight, 3> lightRig(const Lighting& l) {
    return {shading::makeDirectionalLight(l.key.direction, l.key.color, l.key.intensity),
            shading::makeDirectionalLight(l.fill.direction, l.fill.color, l.fill.intensity),
            shading::makeDirectionalLight(l.rim.direction, l.rim.color, l.rim.intensity)};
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
    if (!c.isGiven(BufferId::TriangleId)) return;
    const raster::VisibilityBuffer& vis = c.fb().visibility;
    const std::size_t count = c.fb().draws.triangles.size();
    const std::string name(bufferName(BufferId::TriangleId));
    for (std::size_t i = 0; i < vis.triangle.size(); ++i)
        if (vis.triangle[i] != raster::kNoTriangle && vis.triangle[i] >= count)
            throw InputError(c.given->at(name).source + ": " + name + " at pixel (" + std::to_string(i % vis.width) + ", " +
                             std::to_string(i / vis.width) + ") is " + std::to_string(vis.triangle[i]) + ", but the frame has " +
                             std::to_string(count) + " triangles (and " + std::to_string(raster::kNoTriangle) + " for none)");
}

// Given SSS inputs must give every skin pixel a positive, finite view depth (the blur divides by it).
void checkSkinDepths(FrameContext& c) {
    if (!c.isGiven(BufferId::SkinMask) && !c.isGiven(BufferId::ViewDepth)) return;
    const FrameBuffers& fb = c.fb();
    const std::string_view skin = bufferName(BufferId::SkinMask), depth = bufferName(BufferId::ViewDepth);
    for (std::size_t i = 0; i < fb.skinMask.pixels.size(); ++i) {
        const float d = fb.viewDepth.pixels[i];
        if (fb.skinMask.pixels[i] != 0 && !(d > 0.0f && std::isfinite(d)))
            throw InputError(std::string(groupName(GroupId::Sss)) + ": skin pixel (" + std::to_string(i % fb.skinMask.width) + ", " +
                             std::to_string(i / fb.skinMask.width) + ") has view depth " + std::to_string(d) + "; " + std::string(skin) +
                             " and " + std::string(depth) + " must give every skin pixel a depth > 0");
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

float bloomOffset(const FrameContext& c) { return post::bloomOffset(c.job.bloom.radius); }

}  // namespace

void ensureDraws(FrameContext& c) {
    if (c.drawsBuilt) return;
    c.drawsBuilt = true;
    for (std::size_t m = 0; m < c.frame.cpu.posed.meshes.size(); ++m) {
        const PosedMesh& mesh = c.frame.cpu.posed.meshes[m];
        if (mesh.culled) continue;
        const Scene& scene = c.scenes[static_cast<std::size_t>(mesh.character)];
        for (std::size_t p = 0; p < mesh.primitives.size(); ++p) {
            const Primitive& prim = scene.meshes[mesh.mesh].primitives[p];
            requireTextures(scene, prim.material, c.textures[static_cast<std::size_t>(mesh.character)]);
            const bool doubleSided = prim.material >= 0 && scene.materials[prim.material].doubleSided;
            const bool masked = prim.material >= 0 && scene.materials[prim.material].alphaMode != AlphaMode::Opaque;
            c.draws.push_back({mesh.primitives[p].positions, prim.indices, doubleSided ? raster::CullMode::None : raster::CullMode::Back,
                               masked});
            c.frame.drawSources.push_back({static_cast<int>(m), static_cast<int>(p)});
        }
    }
}

void ensureForwardDraws(FrameContext& c) {
    if (c.forwardDrawsBuilt) return;
    ensureDraws(c);
    const auto start = std::chrono::steady_clock::now();
    for (TextureSet& set : c.textures) set.build();
    c.frame.timings.push_back({std::string(groupName(GroupId::Textures)),
                               std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count()});
    c.forwardDrawsBuilt = true;
    for (const DrawSource& src : c.frame.drawSources) {
        const PosedMesh& mesh = c.frame.cpu.posed.meshes[src.posedMesh];
        const PosedPrimitive& posed = mesh.primitives[src.primitive];
        const std::size_t character = static_cast<std::size_t>(mesh.character);
        const Scene& scene = c.scenes[character];
        const Primitive& prim = scene.meshes[mesh.mesh].primitives[src.primitive];
        c.forwardDraws.push_back({posed.positions, posed.normals, posed.tangents, prim.uv0, prim.uv1, prim.indices,
                                  surfaceMaterial(scene, prim.material, c.textures[character])});
    }
}

void runSkinning(FrameContext& c, const FramePass&) { c.frame.cpu = runCpuPhase(c.scenes, c.job); }

void runShadow(FrameContext& c, const FramePass&) {
    // Nothing drawn: no shadow map (size 0); no pixel will look it up. renderShadowMap draws
    // without back-face culling (docs/pipeline.md §5.3) and without the alpha test (no coverage
    // test is given): masked texels cast shadows.
    ensureShadowFit(c);
    if (shadowCasterBounds(c.frame.cpu.posed).empty()) return;
    // The recycled frame's depth codes and the kept rasterizer buffer serve this map; a frame's
    // own scratch lets the buffer go at once (the memory plan counts it as the pass's transient).
    raster::VisibilityBuffer& vis = c.scratch.shadowVisibility;
    if (vis.depth.empty()) vis.depth = std::move(c.scratch.spare.shadowMap.depth);
    c.fb().shadowMap = shading::renderShadowMap(c.draws, c.fb().shadowFit, shading::shadowMapSize(c.quality), vis);
    if (!c.scratchKept) vis = {};
}

void runRaster(FrameContext& c, const FramePass&) {
    FrameBuffers& fb = c.fb();
    ensureAssembled(c);
    raster::VisibilityBuffer& spare = c.scratch.spare.visibility;
    if (spare.width == c.frame.shadingWidth && spare.height == c.frame.shadingHeight && !spare.depth.empty()) {
        fb.visibility = std::move(spare);
        spare = {};
        fb.visibility.clear();
    } else {
        fb.visibility = raster::VisibilityBuffer(c.frame.shadingWidth, c.frame.shadingHeight);
    }
    const shading::ForwardCoverage coverage{c.forwardDraws, &fb.draws, c.frame.shadingHeight};
    raster::rasterizeVisibility(fb.draws.triangles, fb.visibility, {&shading::alphaCovered, &coverage});
}

void runForward(FrameContext& c, const FramePass&) {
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
                         {fresh(c, &FrameBuffers::hdrColor, width, height).view(), fresh(c, &FrameBuffers::sssAccum, width, height).view(),
                          fresh(c, &FrameBuffers::skinMask, width, height).view(), fresh(c, &FrameBuffers::viewDepth, width, height).view()});
}

namespace {

// The float planes of the SSS blur and of DoF are one allocation, reserved for the larger of the
// two, which `planes` takes from the other pass (DoF runs after the blur; the next frame's blur
// takes it back): the pages the blur touched serve DoF, and a FrameScratch kept across frames
// serves both without a fresh page (a fresh 1080p plane set costs several ms of the kernel
// zeroing it). Reserving touches nothing, so a frame without DoF pays nothing for its share.
void takePostPlanes(FrameContext& c, raster::PixelVector<float>& planes) {
    raster::PixelVector<float>& other =
        &planes == &c.scratch.sssDecoded.values ? c.scratch.dof.planes : c.scratch.sssDecoded.values;
    if (planes.capacity() == 0) planes.swap(other);
    const Frame& f = c.frame;
    const std::size_t floats = std::max(post::sssPlaneFloats(f.shadingWidth, f.shadingHeight),
                                        post::dofScratchFloats(f.internalWidth, f.internalHeight));
    if (planes.capacity() < floats) {
        planes = raster::PixelVector<float>();  // a new size: no copy of the old planes
        planes.reserve(floats);
    }
}

}  // namespace

void runSssBlur(FrameContext& c, const FramePass& p) {
    FrameBuffers& fb = c.fb();
    checkSkinDepths(c);
    takePostPlanes(c, c.scratch.sssDecoded.values);
    const bool vertical = p.pass == PassId::SssBlurV;
    const raster::Image<raster::Rgb16f>& in = imageOf<raster::Rgb16f>(fb, p.inputs[0]);
    raster::Image<raster::Rgb16f>& out = fresh(imageOf<raster::Rgb16f>(fb, p.outputs[0]), imageOf<raster::Rgb16f>(c.scratch.spare, p.outputs[0]), in.width, in.height);
    post::sssBlurPass(sssParams(c.job), vertical ? post::SssDirection::Vertical : post::SssDirection::Horizontal, in.view(),
                      cview(fb.skinMask), cview(fb.viewDepth), c.scratch.sssDecoded, out.view());
}

void runSssComposite(FrameContext& c, const FramePass& p) {
    FrameBuffers& fb = c.fb();
    const raster::Image<raster::Rgba16f>& hdr = imageOf<raster::Rgba16f>(fb, p.inputs[0]);
    post::sssComposite(sssParams(c.job), hdr.view(), cview(fb.sssAccum), cview(fb.sssBlurred), cview(fb.skinMask),
                       fresh(c, &FrameBuffers::hdrSss, hdr.width, hdr.height).view());
}

// Supersampled (output.supersample K > 1): the HDR's K×K blocks averaged, and each block's
// centre view depth (post/resolve.h), at the internal size.
void runResolve(FrameContext& c, const FramePass& p) {
    FrameBuffers& fb = c.fb();
    const Frame& frame = c.frame;
    const raster::Image<raster::Rgba16f>& hdr = imageOf<raster::Rgba16f>(fb, p.inputs[0]);
    post::resolveBlocks(frame.supersample, hdr.view(), fresh(c, &FrameBuffers::hdrResolved, frame.internalWidth, frame.internalHeight).view());
    post::resolveCentres(frame.supersample, cview(fb.viewDepth),
                         fresh(c, &FrameBuffers::viewDepthResolved, frame.internalWidth, frame.internalHeight).view());
}

// The bloom chain, one step of post/bloom.h per pass, on the frame's levels.
void runBloomBright(FrameContext& c, const FramePass& p) {
    // The recycled frame's levels, cleared as new ones are (bloomBrightStep and the steps after
    // it reallocate a level whose size differs).
    post::BloomScratch& bloom = c.fb().bloom;
    if (bloom.bright.empty()) {
        bloom = std::move(c.scratch.spare.bloom);
        c.scratch.spare.bloom = {};
        const auto clear = [](raster::Image<raster::Rgba16f>& level) {
            raster::parallelFill(level.pixels.data(), level.pixels.size(), raster::Rgba16f{});
        };
        clear(bloom.bright);
        for (auto& level : bloom.down) clear(level);
        for (auto& level : bloom.up) clear(level);
        clear(bloom.bloom);
    }
    post::bloomBrightStep(c.job.bloom.threshold, cview(imageOf<raster::Rgba16f>(c.fb(), p.inputs[0])), c.fb().bloom);
}

void runBloomDown(FrameContext& c, const FramePass& p) { post::bloomDownStep(passRow(p.pass).level, bloomOffset(c), c.fb().bloom); }

void runBloomUp(FrameContext& c, const FramePass& p) { post::bloomUpStep(passRow(p.pass).level, bloomOffset(c), c.fb().bloom); }

void runBloomUpsample(FrameContext& c, const FramePass&) {
    post::bloomUpsampleStep(bloomOffset(c), c.frame.internalWidth, c.frame.internalHeight, c.fb().bloom);
}

void runBloomComposite(FrameContext& c, const FramePass& p) {
    FrameBuffers& fb = c.fb();
    const raster::Image<raster::Rgba16f>& hdr = imageOf<raster::Rgba16f>(fb, p.inputs[0]);
    post::bloomComposite(c.job.bloom.intensity, hdr.view(), cview(fb.bloom.bloom), fresh(c, &FrameBuffers::hdrBloom, hdr.width, hdr.height).view());
}

// background_mask (post/dof_mask.h): each rasterized triangle is background when its mesh's node
// or an ancestor is `extras.background` (docs/pipeline.md §5.6).
void runDofMask(FrameContext& c, const FramePass&) {
    ensureAssembled(c);
    checkTriangleIds(c);
    FrameBuffers& fb = c.fb();
    const Frame& frame = c.frame;
    std::vector<std::uint8_t> background(fb.draws.triangles.size());
    for (std::size_t i = 0; i < background.size(); ++i) {
        const DrawSource& src = frame.drawSources[fb.draws.triangles[i].draw];
        background[i] = frame.cpu.posed.meshes[src.posedMesh].background ? 1 : 0;
    }
    const raster::VisibilityBuffer& vis = fb.visibility;
    post::dofBackgroundMask(frame.supersample, {vis.triangle.data(), vis.width, vis.height, vis.width}, background,
                            fresh(c, &FrameBuffers::backgroundMask, frame.internalWidth, frame.internalHeight).view());
}

void runDof(FrameContext& c, const FramePass& p) {
    FrameBuffers& fb = c.fb();
    const raster::Image<raster::Rgba16f>& hdr = imageOf<raster::Rgba16f>(fb, p.inputs[0]);
    takePostPlanes(c, c.scratch.dof.planes);
    post::dof(post::DofParams{c.job.dof.focalDistance, c.job.dof.focalRange, c.job.dof.maxBlur}, c.job.camera.far, hdr.view(),
              cview(fb.backgroundMask), cview(imageOf<float>(fb, p.inputs[1])), c.scratch.dof,
              fresh(c, &FrameBuffers::hdrDof, hdr.width, hdr.height).view());
}

void runTonemap(FrameContext& c, const FramePass& p) {
    const raster::Image<raster::Rgba16f>& hdr = imageOf<raster::Rgba16f>(c.fb(), p.inputs[0]);
    post::tonemap(post::TonemapParams{}, hdr.view(), fresh(c, &FrameBuffers::ldrTonemap, hdr.width, hdr.height).view());
}

void runFxaa(FrameContext& c, const FramePass& p) {
    FrameBuffers& fb = c.fb();
    const raster::Image<raster::Rgba8>& ldr = imageOf<raster::Rgba8>(fb, p.inputs[0]);
    post::FxaaParams params;
    params.preset = c.job.quality == Quality::High ? post::FxaaPreset::P29 : post::FxaaPreset::P15;
    post::fxaa(params, ldr.view(), fresh(c, &FrameBuffers::ldrFxaa, ldr.width, ldr.height).view());
}

// docs/pipeline.md §5.7: to the canvas, bilinear when the internal resolution is lower; alpha 1.
void runBlit(FrameContext& c, const FramePass& p) {
    const raster::Image<raster::Rgba8>& ldr = imageOf<raster::Rgba8>(c.fb(), p.inputs[0]);
    post::upscaleBilinear(ldr.view(), fresh(c, &FrameBuffers::finalImage, c.job.width, c.job.height).view(), /*opaque=*/true);
}

}  // namespace ohref::ref
