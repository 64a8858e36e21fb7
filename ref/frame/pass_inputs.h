// ref/frame/pass_inputs.h: a backend's buffers as input of ohref's passes (`--input BUFFER=FILE[:LAYER]`,
// `render --from PASS --inputs FILE`; docs/passes.md).
//
// A buffer is read from an EXR layer (any part; the layer named LAYER, else the one named after
// the buffer, else the file's only layer) in exactly the channel type ohref writes for it
// (ref/io/output.h): RGBA16F as R G B A HALF, RGB16F as R G B HALF, RGBA8 as R G B A HALF holding
// code/255 (or an 8-bit RGBA PNG), R32F, masks and depths as one FLOAT channel, triangle_id as one
// UINT channel; posed_vertices from a posed vertex file (ref/pose/posed_vertices.h). Masks must hold
// 0 or 1, depths values in [0, 1] (stored as round(z·(2²⁴ − 1)), the DEPTH_COMPONENT24 rule),
// RGBA8 values in [0, 1] (round(v·255)). The size must be the buffer's for the job. Anything
// else is an InputError naming the file, the layer, the buffer and what was expected; nothing
// is rendered or written then.
#pragma once

#include "ref/frame/frame.h"

#include <string>
#include <vector>

namespace ohref::ref {

struct InputSpec {
    std::string buffer;  // the buffer's name (frameBufferDescs)
    std::string file;
    std::string layer;   // "" when not given
};

// Parses "BUFFER=FILE[:LAYER]". A trailing ":name" is a layer when it is snake_case and the
// whole text is not an existing file. Throws InputError for a text without '=' or with an empty
// side.
InputSpec parseInputSpec(const std::string& text);

// Reads and checks the buffer `desc` describes from spec's file.
GivenBuffer loadGivenBuffer(const InputSpec& spec, const BufferDesc& desc);

// The layer names of an EXR (every part, in file order); "" for channels without a prefix.
// Throws InputError when the file cannot be read as an EXR.
std::vector<std::string> exrLayerNames(const std::string& path);

}  // namespace ohref::ref
