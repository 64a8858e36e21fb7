// ref/frame/frame_output.h: a rendered frame's buffers as files (docs/cli.md "The EXR's layers").
//
// Every buffer of docs/pipeline.md's last table that the frame produced is an AOV with a snake_case
// name. Buffers of the internal size are layers of part 0 (`frame`); the canvas image is a layer
// of part 0 when the canvas is the internal size and of part `canvas` otherwise; the shadow map
// and each bloom level are parts of their own (OpenEXR 2 multi-part); supersampled, the shading
// buffers are part `supersampled`. The layers, their order and their parts are the table's
// (ref/frame/pass_table.h: exrLayerOrder, bufferPart). Buffers of passes the preset did not run
// are absent. The passes sheet is one PNG of every internal-size buffer side
// by side, tonemapped for display and labelled, for a person to look at.
#pragma once

#include "ref/frame/frame.h"
#include "ref/scene/job.h"
#include "ref/io/output.h"

#include <string>
#include <vector>

namespace ohref::ref {

// The AOV names this frame can write, in file order.
std::vector<std::string> frameAovNames(const Frame& frame);

// Writes the frame's EXR atomically: the AOVs in `aovs` (all when empty), the job and ohref's
// version in part 0's header. Throws InputError naming an unknown or unavailable AOV.
// `extra` adds "ohref:..." string attributes (e.g. "ohref:pass").
void writeFrameExr(const Frame& frame, const Job& job, const std::string& path, const std::vector<std::string>& aovs,
                   const StringMetadata& extra = {});

// Writes the passes sheet PNG atomically.
void writePassesSheet(const Frame& frame, const std::string& path);

}  // namespace ohref::ref
