// backends/gles/gpu_ibl.h: ohref's own IBL maps (shading/ibl.h, from ref/frame/ibl_cache.h) as GL
// textures, so that both sides shade with the same data.
//
// Every texel ohref stores is already an fp16 value, so RGB16F cubes and an RG16F LUT hold them
// exactly. Faces in GL order (+X, −X, +Y, −Y, +Z, −Z), each level's row 0 uploaded first: ohref's
// CubeMap keeps row 0 at t = 0 and its LUT row 0 at v = 0 (roughness 0), GL's conventions both.
// Sampling: the irradiance cube LINEAR on its one level, the prefiltered cube
// LINEAR_MIPMAP_LINEAR over its 5 levels (textureLod), the LUT LINEAR with CLAMP_TO_EDGE; GLES 3.0
// filters cube maps seamlessly, as ohref's SeamlessCube does (corners may differ). The
// environment cube itself is not uploaded: no pass of the frame samples it.
#pragma once

#include "backends/gles/gl_util.h"
#include "shading/ibl.h"

namespace ohref::gles {

struct GpuIbl {
    Texture irradiance, prefiltered, brdfLut;
    int prefilteredLevels = 0;
};

GpuIbl uploadIbl(const shading::IblMaps& maps);

}  // namespace ohref::gles
