// fuzz/fuzz_image.cpp: the image inputs of `ohref pass --input` and `ohref diff`.
//
// Writes the bytes to a file in the process's temporary folder (input.exr when they start with
// the EXR magic, input.ohpv for the posed vertex magic, input.png otherwise: OpenImageIO then
// tries its other readers too), and reads it with ref::loadGivenBuffer as several buffers of a
// 16x9 job at quality high, one per stored format: hdr_color (RGBA16F), sss_accum (RGB16F),
// view_depth (R32F), ldr_tonemap (RGBA8, EXR or PNG), depth (DEPTH24), triangle_id (R32UI),
// skin_mask (mask), posed_vertices; then with ref::diffImages, the file against itself (every
// layer). An InputError is the expected outcome of bad input; any other exception, a crash, a
// sanitizer report, a leak or a hang is a finding, and so is a file that diffs as different
// from itself. Seeds: `ohref render --width 16 --height 9` EXR and PNG, `ohref pass skinning`
// posed vertices (fuzz/make-corpus.sh).
#include "fuzz/fuzz_util.h"
#include "ref/verify/diff.h"
#include "ref/frame/frame.h"
#include "ref/scene/job.h"
#include "ref/frame/pass_inputs.h"

#include <vector>

namespace {

std::vector<ohref::ref::BufferDesc> buffersUnderTest() {
    using namespace ohref::ref;
    Job job = defaultJob();
    job.width = 16;
    job.height = 9;
    const std::vector<BufferDesc> all = frameBufferDescs(job);
    std::vector<BufferDesc> chosen;
    for (const char* name : {"hdr_color", "sss_accum", "view_depth", "ldr_tonemap", "depth", "triangle_id", "skin_mask",
                             "posed_vertices"})
        if (const BufferDesc* d = findBuffer(all, name)) chosen.push_back(*d);
    return chosen;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace ohref;
    static const std::vector<ref::BufferDesc> buffers = buffersUnderTest();
    const bool exr = fuzz::startsWith(data, size, std::string_view("\x76\x2f\x31\x01", 4));
    const bool posed = fuzz::startsWith(data, size, std::string_view(ref::kPosedVerticesMagic, 8));
    const std::string path = fuzz::writeInput(exr ? "input.exr" : posed ? "input.ohpv" : "input.png", data, size);
    for (const ref::BufferDesc& d : buffers)
        fuzz::expectCleanOrInputError([&] { (void)ref::loadGivenBuffer({d.name, path, ""}, d); });
    if (posed) return 0;
    fuzz::expectCleanOrInputError([&] {
        ref::DiffOptions options;
        options.test = options.reference = path;
        const ref::DiffReport report = ref::diffImages(options);
        for (const ref::LayerReport& layer : report.layers)
            if (!layer.pass) fuzz::fail("a file differs from itself in layer " + layer.layer + ": " + layer.summary);
    });
    return 0;
}
