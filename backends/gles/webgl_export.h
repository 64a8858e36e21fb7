// backends/gles/webgl_export.h: everything the WebGL 2 port (backends/webgl) draws, written into
// a folder a browser reads with fetch(): one manifest.json and one data.bin of little-endian
// arrays that the manifest points into ({"offset", "bytes"}).
//
// The data are ohref-gles's own, computed by the same code: the draws of draw_data.h (bind-pose
// vertex streams, UVs, indices, joint palettes with normal matrices, morph deltas, flat-normal
// corners, material factors and texture slots, in ohref's draw order), ohref's decoded material
// mip chains (shading::makeTexture, float32 RGBA per level), ohref's IBL maps
// (ref::iblForEnvironment: irradiance and prefiltered cube levels float32 RGB, the BRDF LUT float32
// RG), and the frame's CPU-side uniforms (camera, lights, the shadow fit, the SSS kernel, the DoF
// spiral, FXAA's steps, which passes run). The page re-implements no glTF, pose or IBL code.
// `ohref-gles JOB --export-webgl DIR [--mode ids]`; docs/backends.md §5c has the format.
#pragma once

#include "ref/scene/job.h"
#include "ref/scene/scene.h"

#include <span>
#include <string>

namespace ohref::gles {

// Writes DIR/manifest.json and DIR/data.bin (DIR is created). idsMode: de-indexed streams for
// flat triangle IDs, and no IBL or post data. Throws InputError when DIR cannot be written.
// `scenes`: one per character of the job, in order (ref::loadJobScenes); the manifest's texture
// list holds every character's textures the draws use, in first use order.
void exportWebgl(std::span<const ref::Scene> scenes, const ref::Job& job, const std::string& dir, bool idsMode);
inline void exportWebgl(const ref::Scene& scene, const ref::Job& job, const std::string& dir, bool idsMode) {
    exportWebgl(std::span<const ref::Scene>(&scene, 1), job, dir, idsMode);
}

}  // namespace ohref::gles
