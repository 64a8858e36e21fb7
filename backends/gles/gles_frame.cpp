#include "backends/gles/gles_frame.h"

#include "backends/gles/gpu_scene.h"
#include "backends/gles/shaders.h"
#include "post/bloom.h"
#include "post/dof.h"
#include "post/fxaa.h"
#include "post/sss.h"
#include "ref/frame/frame_output.h"
#include "ref/pose/skinning.h"
#include "shading/shadow.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <string_view>
#include <utility>

namespace ohref::gles {

struct GlesRenderer::Programs {
    Program ids, depthOnly, forward, depthCopy, sssBlur, sssComposite, bright, down, up, bloomComposite, dof, tonemap,
        fxaa, blit;
};

namespace {

using ref::BufferId;
using ref::Frame;
using ref::GroupId;
using ref::Job;
using ref::PassId;

const float kClearDepth = 1.0f;

// Runs one pass, waits for the GL to finish it, records its wall time under its name: a kPasses
// group (ref/frame/pass_table.h), or a stage of the GL frame's own ("upload", "skin").
template <class F>
void timed(Frame& frame, std::string_view pass, F&& f) {
    const std::string name(pass);
    const auto start = std::chrono::steady_clock::now();
    f();
    glFinish();
    checkGl(name.c_str());
    frame.timings.push_back({name, std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count()});
}

template <class F>
void timed(Frame& frame, GroupId group, F&& f) {
    timed(frame, ref::groupName(group), std::forward<F>(f));
}

// A program named after the pass it runs.
std::string programName(PassId pass) { return std::string(ref::passName(pass)); }

// Every buffer of the frame, each its own target.
struct Targets {
    RenderTarget shadow, shadowCopy;
    RenderTarget hdrColor, sssAccum, surface, depthCopy;
    Framebuffer forwardFbo;
    RenderTarget sssHorizontal, sssBlurred, hdrSss;
    RenderTarget bright, bloom, hdrBloom;
    std::array<RenderTarget, post::kBloomLevels> down, up;
    RenderTarget hdrDof, ldrTonemap, ldrFxaa, finalImage;
};

struct GeometryPass {
    glm::mat4 viewProjection;
    bool cull = true;       // back faces of single-sided materials (the shadow pass culls nothing)
    bool material = true;  // bind the material (alpha test, shading)
    int width = 0, height = 0;  // the target, for --snap-vertices
};

void drawGeometry(const Program& program, GpuScene& scene, const GeometryPass& pass, const GlesOptions& options) {
    const bool cull = pass.cull, material = pass.material;
    program.use();
    program.set("u_viewProjection", pass.viewProjection);
    program.set("u_snapSize", options.snapVertices ? glm::vec2(static_cast<float>(pass.width), static_cast<float>(pass.height))
                                                   : glm::vec2(0.0f));
    program.set("u_snapSteps", options.snapSteps);
    if (material) program.set("u_explicitLod", options.explicitLod ? 1 : 0);
    glFrontFace(GL_CCW);
    glCullFace(GL_BACK);
    for (const GpuDraw& d : scene.draws()) {
        if (cull && !d.doubleSided) glEnable(GL_CULL_FACE);
        else glDisable(GL_CULL_FACE);
        glUniform1ui(program.uniform("u_firstTriangle"), d.firstTriangle);
        if (material) bindMaterial(program, d);
        glBindVertexArray(d.drawVao.id());
        if (d.indexed) glDrawElements(GL_TRIANGLES, d.triangles * 3, GL_UNSIGNED_INT, nullptr);
        else glDrawArrays(GL_TRIANGLES, 0, d.vertices);
    }
    glDisable(GL_CULL_FACE);
    glBindVertexArray(0);
}

// A DEPTH_COMPONENT24 texture through a shader into R32F (ES cannot read depth back).
void copyDepth(const Program& copy, GLuint depthTexture, const RenderTarget& out) {
    bindTarget(out);
    copy.use();
    copy.bindTexture("u_depth", 0, GL_TEXTURE_2D, depthTexture);
    drawFullscreen();
}

// glClear of every forward attachment: hdr_color to the clear colour, sss_accum to 0, the surface
// to "nothing drawn, background" (view depth 0, skin 0, background 1), depth to 1.
void clearForward(const Job& job) {
    const float clear[4] = {job.background.r, job.background.g, job.background.b, job.background.a};
    const float zero[4] = {0.0f, 0.0f, 0.0f, 0.0f};
    const float surface[4] = {0.0f, 0.0f, 1.0f, 0.0f};
    glClearBufferfv(GL_COLOR, 0, clear);
    glClearBufferfv(GL_COLOR, 1, zero);
    glClearBufferfv(GL_COLOR, 2, surface);
    glClearBufferfv(GL_DEPTH, 0, &kClearDepth);
}

void setLights(const Program& p, const Job& job) {
    const LightUniforms u = lightUniforms(job);
    glUniform3fv(p.uniform("u_toLight"), 3, u.toLight.data());
    glUniform3fv(p.uniform("u_radiance"), 3, u.radiance.data());
}

void sssPasses(const GlesRenderer::Programs& P, const Job& job, Targets& t, int w, int h) {
    const bool high = job.quality == ref::Quality::High;
    const std::vector<glm::vec4> kernel = post::sssKernel(high ? 25 : 17);
    t.sssHorizontal = makeTarget(w, h, TargetFormat::Rgba16f);
    t.sssBlurred = makeTarget(w, h, TargetFormat::Rgba16f);
    t.hdrSss = makeTarget(w, h, TargetFormat::Rgba16f);
    const Program& blur = P.sssBlur;
    blur.use();
    glUniform4fv(blur.uniform("u_kernel"), static_cast<GLsizei>(kernel.size()), &kernel[0].x);
    blur.set("u_taps", static_cast<int>(kernel.size()));
    blur.set("u_sssWidth", job.sss.widthMetres);
    blur.set("u_d2pw", post::sssDistanceToProjectionWindow(job.camera.fovYDegrees));
    blur.bindTexture("u_surface", 1, GL_TEXTURE_2D, t.surface.texture.id());
    const RenderTarget* in[2] = {&t.sssAccum, &t.sssHorizontal};
    const RenderTarget* out[2] = {&t.sssHorizontal, &t.sssBlurred};
    for (int pass = 0; pass < 2; ++pass) {
        bindTarget(*out[pass]);
        blur.set("u_vertical", pass);
        blur.bindTexture("u_colour", 0, GL_TEXTURE_2D, in[pass]->texture.id());
        drawFullscreen();
    }
    bindTarget(t.hdrSss);
    const Program& c = P.sssComposite;
    c.use();
    c.bindTexture("u_hdr", 0, GL_TEXTURE_2D, t.hdrColor.texture.id());
    c.bindTexture("u_accum", 1, GL_TEXTURE_2D, t.sssAccum.texture.id());
    c.bindTexture("u_blurred", 2, GL_TEXTURE_2D, t.sssBlurred.texture.id());
    c.bindTexture("u_surface", 3, GL_TEXTURE_2D, t.surface.texture.id());
    c.set("u_strength", job.sss.strength);
    drawFullscreen();
}

// One Kawase pass (down, or up with the next level added when `add` is given) from src into dst.
void kawase(const Program& p, const RenderTarget& src, const RenderTarget* add, float offset, const RenderTarget& dst) {
    bindTarget(dst);
    p.use();
    p.bindTexture("u_src", 0, GL_TEXTURE_2D, src.texture.id());
    if (add) p.bindTexture("u_add", 1, GL_TEXTURE_2D, add->texture.id());
    p.set("u_hasAdd", add ? 1 : 0);
    p.set("u_offset", offset);
    p.set("u_dstSize", glm::vec2(static_cast<float>(dst.width), static_cast<float>(dst.height)));
    drawFullscreen();
}

void bloomPasses(const GlesRenderer::Programs& P, const Job& job, const RenderTarget& hdr, Targets& t, int w, int h) {
    const float offset = post::bloomOffset(job.bloom.radius);
    t.bright = makeTarget(w, h, TargetFormat::Rgba16f);
    bindTarget(t.bright);
    P.bright.use();
    P.bright.bindTexture("u_hdr", 0, GL_TEXTURE_2D, hdr.texture.id());
    P.bright.set("u_threshold", job.bloom.threshold);
    drawFullscreen();
    const RenderTarget* above = &t.bright;
    for (int k = 0; k < post::kBloomLevels; ++k) {
        t.down[k] = makeTarget(post::bloomLevelSize(above->width), post::bloomLevelSize(above->height), TargetFormat::Rgba16f);
        kawase(P.down, *above, nullptr, offset, t.down[k]);
        above = &t.down[k];
    }
    // U4 = L4 (a copy, as ohref's up[3]); U_k = Up(U_{k+1}) + L_k; bloom = Up(U1).
    t.up[3] = makeTarget(t.down[3].width, t.down[3].height, TargetFormat::Rgba16f);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, t.down[3].fbo.id());
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, t.up[3].fbo.id());
    glBlitFramebuffer(0, 0, t.down[3].width, t.down[3].height, 0, 0, t.up[3].width, t.up[3].height, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    for (int k = 2; k >= 0; --k) {
        t.up[k] = makeTarget(t.down[k].width, t.down[k].height, TargetFormat::Rgba16f);
        kawase(P.up, t.up[k + 1], &t.down[k], offset, t.up[k]);
    }
    t.bloom = makeTarget(w, h, TargetFormat::Rgba16f);
    kawase(P.up, t.up[0], nullptr, offset, t.bloom);
    t.hdrBloom = makeTarget(w, h, TargetFormat::Rgba16f);
    bindTarget(t.hdrBloom);
    P.bloomComposite.use();
    P.bloomComposite.bindTexture("u_hdr", 0, GL_TEXTURE_2D, hdr.texture.id());
    P.bloomComposite.bindTexture("u_bloom", 1, GL_TEXTURE_2D, t.bloom.texture.id());
    P.bloomComposite.set("u_intensity", job.bloom.intensity);
    drawFullscreen();
}

void dofPass(const GlesRenderer::Programs& P, const Job& job, const RenderTarget& hdr, Targets& t, int w, int h) {
    t.hdrDof = makeTarget(w, h, TargetFormat::Rgba16f);
    bindTarget(t.hdrDof);
    const Program& p = P.dof;
    p.use();
    const std::vector<float> spiral = dofSpiral();
    glUniform3fv(p.uniform("u_spiral"), post::kDofTaps, spiral.data());
    p.set("u_focalDistance", job.dof.focalDistance);
    p.set("u_focalRange", job.dof.focalRange);
    p.set("u_maxBlur", job.dof.maxBlur);
    p.set("u_clearDepth", job.camera.far);
    p.bindTexture("u_hdr", 0, GL_TEXTURE_2D, hdr.texture.id());
    p.bindTexture("u_surface", 1, GL_TEXTURE_2D, t.surface.texture.id());
    drawFullscreen();
}

void fxaaPass(const Program& p, bool high, const RenderTarget& in, const RenderTarget& out) {
    bindTarget(out);
    p.use();
    p.set("u_steps", high ? 12 : 8);
    glUniform1fv(p.uniform("u_step"), 12, fxaaSteps(high).data());
    const post::FxaaParams defaults;
    p.set("u_subpix", defaults.subpix);
    p.set("u_edgeThreshold", defaults.edgeThreshold);
    p.set("u_edgeThresholdMin", defaults.edgeThresholdMin);
    p.bindTexture("u_ldr", 0, GL_TEXTURE_2D, in.texture.id());
    drawFullscreen();
}

// Every buffer the frame ran into ohref's buffers (rows flipped to top first by gl_util); the
// surface target splits into view_depth, skin_mask and, with DoF, background_mask.
void readBack(const Targets& t, const shading::ShadowFit* fit, Frame& frame) {
    const int w = frame.internalWidth, h = frame.internalHeight;
    ref::FrameBuffers& fb = frame.buffers;
    if (fit) {
        fb.shadowFit = *fit;
        const raster::Image<float> depth = readR32f(t.shadowCopy);
        fb.shadowMap.size = depth.width;
        fb.shadowMap.depth.resize(depth.pixels.size());
        for (std::size_t i = 0; i < depth.pixels.size(); ++i) fb.shadowMap.depth[i] = raster::toDepthCode(depth.pixels[i]);
    }
    fb.visibility = raster::VisibilityBuffer(w, h);
    const raster::Image<float> depth = readR32f(t.depthCopy);
    for (std::size_t i = 0; i < depth.pixels.size(); ++i) fb.visibility.depth[i] = raster::toDepthCode(depth.pixels[i]);
    fb.hdrColor = readRgba16f(t.hdrColor);
    fb.sssAccum = readRgb16f(t.sssAccum);
    const raster::Image<raster::Rgba32f> surface = readRgba32f(t.surface);
    fb.viewDepth = raster::Image<float>(w, h);
    fb.skinMask = raster::Image<std::uint8_t>(w, h);
    for (std::size_t i = 0; i < surface.pixels.size(); ++i) {
        fb.viewDepth.pixels[i] = surface.pixels[i].r;
        fb.skinMask.pixels[i] = surface.pixels[i].g != 0.0f ? 1 : 0;
    }
    if (frame.ran(GroupId::Sss)) {
        fb.sssHorizontal = readRgb16f(t.sssHorizontal);
        fb.sssBlurred = readRgb16f(t.sssBlurred);
        fb.hdrSss = readRgba16f(t.hdrSss);
    }
    if (frame.ran(GroupId::Bloom)) {
        fb.bloom.bright = readRgba16f(t.bright);
        for (int k = 0; k < post::kBloomLevels; ++k) {
            fb.bloom.down[k] = readRgba16f(t.down[k]);
            fb.bloom.up[k] = readRgba16f(t.up[k]);
        }
        fb.bloom.bloom = readRgba16f(t.bloom);
        fb.hdrBloom = readRgba16f(t.hdrBloom);
    }
    if (frame.ran(GroupId::Dof)) {
        fb.backgroundMask = raster::Image<std::uint8_t>(w, h);
        for (std::size_t i = 0; i < surface.pixels.size(); ++i) fb.backgroundMask.pixels[i] = surface.pixels[i].b != 0.0f ? 1 : 0;
        fb.hdrDof = readRgba16f(t.hdrDof);
    }
    fb.ldrTonemap = readRgba8(t.ldrTonemap);
    if (frame.ran(GroupId::Fxaa)) fb.ldrFxaa = readRgba8(t.ldrFxaa);
    fb.finalImage = readRgba8(t.finalImage);
}

}  // namespace

GlesRenderer::GlesRenderer(const GlesOptions& options) : options_(options), programs_(std::make_unique<Programs>()) {
    namespace s = shaders;
    Programs& p = *programs_;
    p.ids = Program("ids", s::kGeometryVertex, std::string(s::kMaterialPrologue) + s::kIdsFragment);
    p.depthOnly = Program(programName(PassId::Shadow), s::kGeometryVertex, s::kDepthOnlyFragment);
    p.forward = Program(programName(PassId::Forward), s::kGeometryVertex, std::string(s::kMaterialPrologue) + s::kForwardFragment);
    p.depthCopy = Program("depth copy", s::kFullscreenVertex, s::kDepthCopyFragment);
    p.sssBlur = Program("sss blur", s::kFullscreenVertex, s::kSssBlurFragment);
    p.sssComposite = Program("sss composite", s::kFullscreenVertex, s::kSssCompositeFragment);
    p.bright = Program("bloom bright", s::kFullscreenVertex, s::kBloomBrightFragment);
    p.down = Program("kawase down", s::kFullscreenVertex, s::kKawaseDownFragment);
    p.up = Program("kawase up", s::kFullscreenVertex, s::kKawaseUpFragment);
    p.bloomComposite = Program("bloom composite", s::kFullscreenVertex, s::kBloomCompositeFragment);
    p.dof = Program(programName(PassId::Dof), s::kFullscreenVertex, s::kDofFragment);
    p.tonemap = Program(programName(PassId::Tonemap), s::kFullscreenVertex, s::kTonemapFragment);
    p.fxaa = Program(programName(PassId::Fxaa), s::kFullscreenVertex, s::kFxaaFragment);
    p.blit = Program(programName(PassId::Blit), s::kFullscreenVertex, s::kBlitFragment);
}

GlesRenderer::~GlesRenderer() = default;

Frame GlesRenderer::renderFrame(std::span<const ref::Scene> scenes, const Job& job, const GpuIbl* ibl) {
    const Programs& P = *programs_;
    Frame frame;
    ref::internalSize(job.quality, job.width, job.height, frame.internalWidth, frame.internalHeight);
    const int w = frame.internalWidth, h = frame.internalHeight;
    const int quality = ref::qualityIndex(job.quality);
    const bool high = job.quality == ref::Quality::High;
    // Which groups run: the table's (ref/frame/pass_table.h) for the job at the internal size
    // (this backend does not supersample).
    ref::Job internal = job;
    internal.supersample = 1;
    const auto runs = [&](GroupId group) { return ref::groupRuns(group, internal); };
    Targets t;

    timed(frame, GroupId::Cpu, [&] { frame.cpu = ref::runCpuPhase(scenes, job); });
    std::unique_ptr<GpuScene> gpu;
    timed(frame, "upload", [&] { gpu = std::make_unique<GpuScene>(scenes, frame.cpu, job, false, options_.engineTextures); });
    timed(frame, "skin", [&] { gpu->skin(); });

    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    shading::ShadowFit fit;
    bool hasShadow = false;
    timed(frame, GroupId::Shadow, [&] {
        // Culled meshes are skipped by the shadow pass too (they make no draws).
        const ref::Aabb casters = ref::shadowCasterBounds(frame.cpu.posed);
        if (casters.empty()) return;
        hasShadow = true;
        fit = shading::fitShadow(casters.min, casters.max, job.lighting.key.direction);
        const int size = shading::shadowMapSize(quality);
        t.shadow = makeTarget(size, size, TargetFormat::Depth24);
        bindTarget(t.shadow);
        glClearBufferfv(GL_DEPTH, 0, &kClearDepth);
        drawGeometry(P.depthOnly, *gpu, {fit.viewProjection(), /*cull=*/false, /*material=*/false, size, size}, options_);
        glDisable(GL_DEPTH_TEST);
        t.shadowCopy = makeTarget(size, size, TargetFormat::R32f);
        copyDepth(P.depthCopy, t.shadow.texture.id(), t.shadowCopy);
        glEnable(GL_DEPTH_TEST);
    });

    timed(frame, GroupId::Forward, [&] {
        t.hdrColor = makeTarget(w, h, TargetFormat::Rgba16f, /*withDepth=*/true);
        t.sssAccum = makeTarget(w, h, TargetFormat::Rgba16f);
        t.surface = makeTarget(w, h, TargetFormat::Rgba32f);
        t.forwardFbo = makeMrtFramebuffer({&t.hdrColor, &t.sssAccum, &t.surface}, t.hdrColor.depth.id());
        glViewport(0, 0, w, h);
        clearForward(job);
        const Program& p = P.forward;
        p.use();
        p.set("u_cameraPosWorld", job.camera.position);
        p.set("u_view", frame.cpu.camera.view);
        setLights(p, job);
        p.set("u_hasShadow", hasShadow ? 1 : 0);
        p.set("u_pcfKernel", static_cast<int>(shading::pcfKernel(quality)));
        p.set("u_lightViewProjection", fit.viewProjection());
        if (hasShadow) p.bindTexture("u_shadowMap", 0, GL_TEXTURE_2D, t.shadow.texture.id());
        p.set("u_hasIbl", ibl ? 1 : 0);
        if (ibl) {
            p.set("u_maxReflectionLod", static_cast<float>(ibl->prefilteredLevels - 1));
            p.bindTexture("u_irradiance", 1, GL_TEXTURE_CUBE_MAP, ibl->irradiance.id());
            p.bindTexture("u_prefiltered", 2, GL_TEXTURE_CUBE_MAP, ibl->prefiltered.id());
            p.bindTexture("u_brdfLut", 3, GL_TEXTURE_2D, ibl->brdfLut.id());
        }
        drawGeometry(p, *gpu, {frame.cpu.camera.viewProjection(), true, true, w, h}, options_);
        glDisable(GL_DEPTH_TEST);
        t.depthCopy = makeTarget(w, h, TargetFormat::R32f);
        copyDepth(P.depthCopy, t.hdrColor.depth.id(), t.depthCopy);
    });
    for (int unit = 4; unit < 4 + kSlotCount; ++unit) glBindSampler(static_cast<GLuint>(unit), 0);

    // docs/pipeline.md §5.5–5.7; a pass the preset disables does not run.
    const RenderTarget* hdr = &t.hdrColor;
    if (runs(GroupId::Sss)) timed(frame, GroupId::Sss, [&] {
        sssPasses(P, job, t, w, h);
        hdr = &t.hdrSss;
    });
    if (runs(GroupId::Bloom)) timed(frame, GroupId::Bloom, [&] {
        bloomPasses(P, job, *hdr, t, w, h);
        hdr = &t.hdrBloom;
    });
    if (runs(GroupId::Dof)) timed(frame, GroupId::Dof, [&] {
        dofPass(P, job, *hdr, t, w, h);
        hdr = &t.hdrDof;
    });
    timed(frame, GroupId::Tonemap, [&] {
        t.ldrTonemap = makeTarget(w, h, TargetFormat::Rgba8);
        bindTarget(t.ldrTonemap);
        P.tonemap.use();
        P.tonemap.bindTexture("u_hdr", 0, GL_TEXTURE_2D, hdr->texture.id());
        drawFullscreen();
    });
    const RenderTarget* ldr = &t.ldrTonemap;
    if (runs(GroupId::Fxaa)) timed(frame, GroupId::Fxaa, [&] {
        t.ldrFxaa = makeTarget(w, h, TargetFormat::Rgba8);
        fxaaPass(P.fxaa, high, t.ldrTonemap, t.ldrFxaa);
        ldr = &t.ldrFxaa;
    });
    timed(frame, GroupId::Blit, [&] {
        t.finalImage = makeTarget(job.width, job.height, TargetFormat::Rgba8);
        bindTarget(t.finalImage);
        P.blit.use();
        P.blit.bindTexture("u_ldr", 0, GL_TEXTURE_2D, ldr->texture.id());
        P.blit.set("u_dstSize", glm::vec2(static_cast<float>(job.width), static_cast<float>(job.height)));
        drawFullscreen();
    });

    readBack(t, hasShadow ? &fit : nullptr, frame);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    return frame;
}

Frame GlesRenderer::renderIds(std::span<const ref::Scene> scenes, const Job& job) {
    const Programs& P = *programs_;
    Frame frame;
    ref::internalSize(job.quality, job.width, job.height, frame.internalWidth, frame.internalHeight);
    const int w = frame.internalWidth, h = frame.internalHeight;
    RenderTarget ids, depthCopy;
    timed(frame, GroupId::Cpu, [&] { frame.cpu = ref::runCpuPhase(scenes, job); });
    std::unique_ptr<GpuScene> gpu;
    timed(frame, "upload", [&] { gpu = std::make_unique<GpuScene>(scenes, frame.cpu, job, /*deindexed=*/true, options_.engineTextures); });
    timed(frame, "skin", [&] { gpu->skin(); });
    timed(frame, GroupId::Raster, [&] {
        ids = makeTarget(w, h, TargetFormat::R32ui, /*withDepth=*/true);
        bindTarget(ids);
        const GLuint none[4] = {raster::kNoTriangle, 0, 0, 0};
        glClearBufferuiv(GL_COLOR, 0, none);
        glClearBufferfv(GL_DEPTH, 0, &kClearDepth);
        glEnable(GL_DEPTH_TEST);
        glDepthFunc(GL_LESS);
        drawGeometry(P.ids, *gpu, {frame.cpu.camera.viewProjection(), true, true, w, h}, options_);
        glDisable(GL_DEPTH_TEST);
        depthCopy = makeTarget(w, h, TargetFormat::R32f);
        copyDepth(P.depthCopy, ids.depth.id(), depthCopy);
    });
    for (int unit = 4; unit < 4 + kSlotCount; ++unit) glBindSampler(static_cast<GLuint>(unit), 0);
    frame.buffers.visibility = raster::VisibilityBuffer(w, h);
    const raster::Image<std::uint32_t> id = readR32ui(ids);
    const raster::Image<float> depth = readR32f(depthCopy);
    for (std::size_t i = 0; i < id.pixels.size(); ++i) {
        frame.buffers.visibility.triangle[i] = id.pixels[i];
        frame.buffers.visibility.depth[i] = raster::toDepthCode(depth.pixels[i]);
    }
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    return frame;
}

std::vector<std::string> glesAovs(const Frame& frame, bool idsMode) {
    const std::string depth(ref::bufferName(BufferId::Depth)), triangleId(ref::bufferName(BufferId::TriangleId));
    if (idsMode) return {depth, triangleId};
    std::vector<std::string> names = ref::frameAovNames(frame);
    names.erase(std::remove(names.begin(), names.end(), triangleId), names.end());
    return names;
}

}  // namespace ohref::gles
