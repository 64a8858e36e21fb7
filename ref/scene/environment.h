// ref/scene/environment.h: the job's environment, an equirectangular HDR image in linear RGB.
//
// `builtin:studio` is procedural (ref/scene/builtin/builtin_studio.h); anything else is a file: a
// Radiance .hdr read by ref/io/radiance_hdr.h, or whatever OpenImageIO reads (.exr, ...) through
// the image plugin (ref/io/image_library.h). Row 0 is the top row (v = 0 looks up, docs/algorithms.md §9.8). Writing an
// environment (export-scene's studio.exr) is atomic and byte-stable (no timestamps).
#pragma once

#include "raster/image.h"

#include <string>

namespace ohref::ref {

using EnvironmentImage = raster::Image<raster::Rgb32f>;

// Throws InputError naming the file when it is missing, unreadable, or holds non-finite values.
EnvironmentImage loadEnvironment(const std::string& pathOrBuiltin);

// Writes a float32 RGB EXR atomically. Throws InputError when it cannot.
void writeEnvironmentExr(const EnvironmentImage& image, const std::string& path);

}  // namespace ohref::ref
