// backends/gles/shaders.h: the GLSL ES 3.00 sources of every pass, one string per shader.
//
// The sources are the files of backends/shaders/ (one per shader, with the comments on their
// decisions), embedded at configure time by backends/shaders/shaders.cmake into a generated .cpp,
// so ohref-gles stays one self-contained binary; the WebGL backend (backends/webgl) loads the same
// files, so the two ports run the same shader text.
//
// Each shader reproduces the math of the ohref unit named beside it, in the same float32 order
// (the unit's header documents it); the comments in the sources say where GLSL can round
// differently (FMA contraction, pow/exp/sqrt accuracy, bilinear weight precision). Only WebGL 2
// features: no compute, no geometry shaders, no gl_PrimitiveID (the IDs come from gl_VertexID of
// de-indexed draws), no image load/store.
#pragma once

namespace ohref::gles::shaders {

// skin.vert, skin.frag: docs/pipeline.md §5.2 through transform feedback (ref/pose/skinning.h).
extern const char* const kSkinVertex;
extern const char* const kSkinFragment;  // never runs (RASTERIZER_DISCARD)

// geometry.vert, material_prologue.glsl, ids.frag, depth_only.frag, forward.frag: the geometry passes.
extern const char* const kGeometryVertex;   // posed world position → clip (camera or light)
// The material uniforms and UV/base-colour helpers; the ids and forward fragment shaders are
// compiled as kMaterialPrologue + their body.
extern const char* const kMaterialPrologue;
extern const char* const kIdsFragment;      // flat triangle IDs (--mode ids), alpha test
extern const char* const kDepthOnlyFragment;  // the shadow pass (no colour)
extern const char* const kForwardFragment;  // docs/pipeline.md §5.4 (shading/forward.h)

// fullscreen.vert and the *.frag of the post passes (post/*.h).
extern const char* const kFullscreenVertex;
extern const char* const kDepthCopyFragment;  // DEPTH_COMPONENT24 → R32F (ES cannot read depth)
extern const char* const kSssBlurFragment;    // post/sss.h sssBlur, one direction
extern const char* const kSssCompositeFragment;
extern const char* const kBloomBrightFragment;  // post/bloom.h
extern const char* const kKawaseDownFragment;
extern const char* const kKawaseUpFragment;     // with the additive level (u_add) or without
extern const char* const kBloomCompositeFragment;
extern const char* const kDofFragment;          // post/dof.h
extern const char* const kTonemapFragment;      // post/tonemap.h
extern const char* const kFxaaFragment;         // post/fxaa.h
extern const char* const kBlitFragment;         // post/upscale.h

// The implementation probe (backends/gles/probe.h, docs/profiles.md).
extern const char* const kProbeStoreFragment;
extern const char* const kProbeSampleFragment;
extern const char* const kProbeGeometryVertex;
extern const char* const kProbeGeometryFragment;
extern const char* const kProbeDepthFragment;

}  // namespace ohref::gles::shaders
