// fuzz/fuzz_job.cpp: job JSON (ref/scene/job.h, docs/job.md).
//
// Feeds the bytes as job text to ref::parseJob. When it parses, the job is written with
// ref::jobToJson, parsed again and written again: the two texts must be the same (a job that
// reads back as another job is a finding). The job's path is absolute, so relative paths in it
// resolve to absolute ones on the first parse and stay as they are on the second. An InputError
// on the first parse is the expected outcome of bad input; an InputError on the second (ohref
// wrote a job it refuses), any other exception, a crash, a sanitizer report, a leak or a hang is
// a finding. Seeds: golden/jobs/*.json (fuzz/make-corpus.sh).
#include "fuzz/fuzz_util.h"
#include "ref/scene/job.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace ohref;
    static const std::string kPath = "/fuzz-job/job.json";
    const std::string text(reinterpret_cast<const char*>(data), size);
    std::string first;
    try {
        first = ref::jobToJson(ref::parseJob(text, kPath));
    } catch (const InputError&) {
        return 0;
    }
    std::string second;
    try {
        second = ref::jobToJson(ref::parseJob(first, kPath));
    } catch (const InputError& e) {
        fuzz::fail(std::string("jobToJson wrote a job that parseJob refuses: ") + e.what() + "\n" + first);
    }
    if (first != second) fuzz::fail("the job changed in a round trip:\n" + first + "---\n" + second);
    return 0;
}
