// tests/robustness_test.cpp: inputs the fuzzers found (fuzz/regressions/<target>/), each through the
// API its target feeds, ending in a clean InputError (docs/robustness.md "Findings become
// regression tests").
#include "ref/verify/diff.h"
#include "ref/io/error.h"
#include "ref/frame/frame.h"
#include "ref/scene/job.h"
#include "ref/frame/pass_inputs.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace ohref::ref {
namespace {

// The committed regression input of `target` (fuzz/regressions/<target>/<name>).
std::string regression(const std::string& target, const std::string& name) {
    return std::string(OHREF_SOURCE_DIR) + "/fuzz/regressions/" + target + "/" + name;
}

// fuzz/regressions/fuzz_image/truncated-idat.png (fuzz_image, in CI): a 16x9 PNG whose second IDAT
// chunk ends early. OpenImageIO's PNG reader fails while decoding; ohref must report it as bad
// input (under ASan the run also checks that ohref leaks nothing: OpenImageIO's own leak on this
// path is the one entry of scripts/lsan.supp).
TEST(Robustness, TruncatedPngIsAnInputErrorForAnRgba8Input) {
    const std::string path = regression("fuzz_image", "truncated-idat.png");
    Job job = defaultJob();
    job.width = 16;
    job.height = 9;
    const std::vector<BufferDesc> buffers = frameBufferDescs(job);
    try {
        loadGivenBuffer({"ldr_tonemap", path, ""}, *findBuffer(buffers, "ldr_tonemap"));
        ADD_FAILURE() << "a truncated PNG was read";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find(path + ": cannot read"), std::string::npos) << e.what();
    }
}

// fuzz/regressions/fuzz_image/attribute-larger-than-file.exr (fuzz_image, a longer run: a timeout):
// a 3.9 KB EXR one of whose header attributes claims 1.4 GB. OpenEXR allocated that much before
// finding the file's end, once for each buffer fuzz_image reads it as and once for the diff
// (ASan clears each allocation's shadow: over 10 s in all).
// ref/io/exr_header_check.h now refuses it before OpenEXR opens it, for every buffer and for diff.
TEST(Robustness, AnExrAttributeLargerThanTheFileIsRefusedBeforeOpenExrReadsIt) {
    const std::string path = regression("fuzz_image", "attribute-larger-than-file.exr");
    const std::string expected = path + ": cannot read: not a valid EXR: part 0: attribute '";
    Job job = defaultJob();
    job.width = 16;
    job.height = 9;
    const std::vector<BufferDesc> buffers = frameBufferDescs(job);
    for (const char* name : {"hdr_color", "view_depth", "depth", "triangle_id", "skin_mask"}) {
        try {
            loadGivenBuffer({name, path, ""}, *findBuffer(buffers, name));
            ADD_FAILURE() << name << ": the file was read";
        } catch (const InputError& e) {
            EXPECT_EQ(std::string(e.what()).rfind(expected, 0), 0u) << name << ": " << e.what();
            EXPECT_NE(std::string(e.what()).find("claims 1416789223 bytes"), std::string::npos) << e.what();
        }
    }
    DiffOptions options;
    options.test = options.reference = path;
    try {
        (void)diffImages(options);
        ADD_FAILURE() << "diff read the file";
    } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()).rfind(expected, 0), 0u) << e.what();
    }
}

}  // namespace
}  // namespace ohref::ref
