// ref/app/pass_command.h: the pass-isolation commands (docs/passes.md, docs/cli.md):
//
//   ohref passes [JOB] [--json]                      the job's passes with their buffers
//   ohref pass NAME [JOB] --input B=F[:L] ... -o OUT  one pass (or one kPasses group) on given buffers
//   ohref render [JOB] --from PASS --inputs FILE      the frame from PASS on, from a backend's buffers
//   ohref render [JOB] --input B=F[:L]                the whole frame with some buffers replaced
//
// planPassRun checks everything a run needs before anything is rendered: the pass exists (and
// runs at the job's preset), every --input names a buffer the range reads, each given file has
// the buffer in the right size and format, and for --from, every buffer the range reads from
// before it is in the --inputs file (or given). Problems are InputErrors naming the pass, the
// buffer, the file and the layer.
#pragma once

#include "ref/frame/frame.h"
#include "ref/scene/job.h"

#include <string>
#include <vector>

namespace ohref::ref {

struct PassRun {
    std::vector<PassDesc> passes;  // framePasses(job)
    int first = 0, last = 0;       // the range asked for, [first, last)
    GivenBuffers given;
    std::vector<int> toRun;        // passesToRun
    std::string describe() const;  // "posed_vertices from a.ohpv, shadow_depth by the reference (shadow)"
    bool runs(std::string_view pass) const;
    std::vector<std::string> outputs() const;  // the range's outputs, in order
};

struct PassRunRequest {
    std::string pass;                     // "" for the whole frame; a pass or a kPasses group
    bool toEnd = false;                   // --from: the pass and everything after it
    std::vector<std::string> inputSpecs;  // BUFFER=FILE[:LAYER]
    std::string inputsFile;               // --inputs: an EXR holding the range's inputs (with toEnd)
};

PassRun planPassRun(const Job& job, const PassRunRequest& request);

// `ohref passes`: the job's passes, their inputs and outputs, and every buffer's format and size.
std::string describePasses(const Job& job, bool json);

}  // namespace ohref::ref
