# backends/shaders/shaders.cmake: the GLSL ES 3.00 sources of every pass, one file per shader,
# shared by ohref-gles (embedded here, at configure time, as raw string literals) and the WebGL
# backend (backends/webgl, which fetches the same files), so the two ports cannot drift.
#
# OHREF_SHADERS lists "C++ name=file". ohref_embed_shaders(OUT) writes OUT, a .cpp that defines
# each name in namespace ohref::gles::shaders (declared in backends/gles/shaders.h) as the file's
# text, through cmake/embed_text.cmake.
set(OHREF_SHADER_DIR ${CMAKE_CURRENT_LIST_DIR})
set(OHREF_SHADERS
  kSkinVertex=skin.vert kSkinFragment=skin.frag
  kGeometryVertex=geometry.vert kMaterialPrologue=material_prologue.glsl kIdsFragment=ids.frag
  kDepthOnlyFragment=depth_only.frag kForwardFragment=forward.frag
  kFullscreenVertex=fullscreen.vert kDepthCopyFragment=depth_copy.frag kSssBlurFragment=sss_blur.frag
  kSssCompositeFragment=sss_composite.frag kBloomBrightFragment=bloom_bright.frag
  kKawaseDownFragment=kawase_down.frag kKawaseUpFragment=kawase_up.frag
  kBloomCompositeFragment=bloom_composite.frag kDofFragment=dof.frag kTonemapFragment=tonemap.frag
  kFxaaFragment=fxaa.frag kBlitFragment=blit.frag
  kProbeStoreFragment=probe_store.frag kProbeSampleFragment=probe_sample.frag
  kProbeGeometryVertex=probe_geometry.vert kProbeGeometryFragment=probe_geometry.frag
  kProbeDepthFragment=probe_depth.frag)

include(${CMAKE_SOURCE_DIR}/cmake/embed_text.cmake)
function(ohref_embed_shaders out)
  ohref_embed_text(${out} backends/gles/shaders.h ohref::gles::shaders ${OHREF_SHADER_DIR} ohref_glsl ${OHREF_SHADERS})
endfunction()
