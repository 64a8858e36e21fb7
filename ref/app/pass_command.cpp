#include "ref/app/pass_command.h"

#include "ref/io/error.h"
#include "ref/frame/pass_inputs.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <set>

namespace ohref::ref {

namespace {

const char* qualityName(Quality q) { return q == Quality::High ? "high" : q == Quality::Medium ? "medium" : "low"; }

std::string joined(const std::vector<std::string>& names) {
    std::string out;
    for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
    return out.empty() ? "none" : out;
}

bool contains(const std::vector<std::string>& v, const std::string& s) { return std::find(v.begin(), v.end(), s) != v.end(); }

// Why `name` is not a pass of this job: it runs at another preset or with DoF on, or it does not exist.
[[noreturn]] void noSuchPass(const Job& job, const std::string& name) {
    Job everything = job;
    everything.quality = Quality::High;
    everything.dof.enabled = true;
    if (findPass(framePasses(everything), name) >= 0)
        throw InputError("pass " + name + " does not run for this job (quality " + qualityName(job.quality) +
                         (job.dof.enabled ? "" : ", dof disabled") + "; docs/pipeline.md §4)");
    std::vector<std::string> names;
    for (const PassDesc& p : framePasses(everything)) names.push_back(p.name);
    for (const PassInfo& g : kPasses)
        if (!contains(names, std::string(g.name))) names.push_back(std::string(g.name));
    throw InputError("unknown pass " + name + " (passes: " + joined(names) + ")");
}

std::string sizeText(const BufferDesc& b) {
    return b.format == BufferFormat::Vertices ? std::string("the scene's vertices") : std::to_string(b.width) + "x" + std::to_string(b.height);
}

// What passes [first, last) read, and of that what comes from before the range, in order.
struct RangeReads {
    std::vector<std::string> reads, external;
};

RangeReads rangeReads(const std::vector<PassDesc>& passes, int first, int last) {
    RangeReads r;
    std::vector<std::string> produced;
    for (int i = first; i < last; ++i) {
        for (const std::string& b : passes[i].inputs) {
            if (!contains(r.reads, b)) r.reads.push_back(b);
            if (!contains(produced, b) && !contains(r.external, b)) r.external.push_back(b);
        }
        produced.insert(produced.end(), passes[i].outputs.begin(), passes[i].outputs.end());
    }
    return r;
}

}  // namespace

bool PassRun::runs(std::string_view pass) const {
    return std::any_of(toRun.begin(), toRun.end(), [&](int i) { return passes[i].name == pass; });
}

std::vector<std::string> PassRun::outputs() const {
    std::vector<std::string> out;
    for (int i = first; i < last; ++i) out.insert(out.end(), passes[i].outputs.begin(), passes[i].outputs.end());
    return out;
}

std::string PassRun::describe() const {
    // The range's inputs from outside it, each from its file or by the reference's passes.
    const std::vector<std::string> external = rangeReads(passes, first, last).external;
    std::string out;
    for (const std::string& b : external) {
        std::string from;
        if (given.count(b)) {
            from = "from " + given.at(b).source;
        } else {
            for (int i : toRun)
                if (i < first && contains(passes[i].outputs, b)) from = "by the reference (pass " + passes[i].name + ")";
        }
        out += (out.empty() ? "" : ", ") + b + " " + from;
    }
    for (const auto& [name, buffer] : given)
        if (!contains(external, name)) out += (out.empty() ? "" : ", ") + name + " from " + buffer.source + " (replacing the range's own)";
    return out.empty() ? "no inputs" : out;
}

PassRun planPassRun(const Job& job, const PassRunRequest& request) {
    PassRun run;
    run.passes = framePasses(job);
    const int n = static_cast<int>(run.passes.size());
    if (request.pass.empty()) {
        run.first = 0, run.last = n;
    } else {
        run.first = findPass(run.passes, request.pass);
        if (run.first < 0) noSuchPass(job, request.pass);
        run.last = request.toEnd ? n : passRangeEnd(run.passes, request.pass);
    }
    const std::string what = request.pass.empty() ? std::string("the frame")
                             : request.toEnd      ? "the frame from " + request.pass
                                                  : "pass " + request.pass;

    const RangeReads range = rangeReads(run.passes, run.first, run.last);
    const std::vector<std::string>& reads = range.reads;
    const std::vector<std::string>& external = range.external;

    const std::vector<BufferDesc> buffers = frameBufferDescs(job);
    std::vector<InputSpec> specs;
    for (const std::string& text : request.inputSpecs) {
        const InputSpec spec = parseInputSpec(text);
        if (!findBuffer(buffers, spec.buffer)) {
            std::vector<std::string> names;
            for (const BufferDesc& b : buffers) names.push_back(b.name);
            throw InputError("--input " + text + ": unknown buffer " + spec.buffer + " (buffers: " + joined(names) + ")");
        }
        if (!contains(reads, spec.buffer))
            throw InputError("--input " + text + ": " + what + " does not read " + spec.buffer + " (it reads: " + joined(reads) + ")");
        if (std::any_of(specs.begin(), specs.end(), [&](const InputSpec& s) { return s.buffer == spec.buffer; }))
            throw InputError("--input " + text + ": " + spec.buffer + " is given twice");
        specs.push_back(spec);
    }
    if (!request.inputsFile.empty()) {
        // Every image buffer the range reads from before it; posed_vertices is no image (--input it).
        const std::vector<std::string> layers = exrLayerNames(request.inputsFile);
        std::vector<std::string> missing;
        for (const std::string& b : external) {
            if (b == bufferName(BufferId::PosedVertices) || std::any_of(specs.begin(), specs.end(), [&](const InputSpec& s) { return s.buffer == b; })) continue;
            if (!contains(layers, b))
                missing.push_back(b);
            else
                specs.push_back({b, request.inputsFile, b});
        }
        if (!missing.empty())
            throw InputError(request.inputsFile + ": " + what + " reads " + joined(missing) + ", which the file lacks (it has: " +
                             joined(layers) + "); give them with --input BUFFER=FILE[:LAYER]");
    }
    for (const InputSpec& spec : specs) run.given.emplace(spec.buffer, loadGivenBuffer(spec, *findBuffer(buffers, spec.buffer)));

    std::set<std::string> givenNames;
    for (const auto& [name, buffer] : run.given) givenNames.insert(name);
    run.toRun = passesToRun(run.passes, run.first, run.last, givenNames);
    return run;
}

std::string describePasses(const Job& job, bool json) {
    const std::vector<PassDesc> passes = framePasses(job);
    const std::vector<BufferDesc> buffers = frameBufferDescs(job);
    std::vector<std::string> used;
    for (const PassDesc& p : passes) used.insert(used.end(), p.outputs.begin(), p.outputs.end());
    int w = 0, h = 0;
    internalSize(job.quality, job.width, job.height, w, h);
    if (json) {
        nlohmann::ordered_json j;
        j["scene"] = job.scene;
        j["quality"] = qualityName(job.quality);
        j["canvas"] = {job.width, job.height};
        j["internal"] = {w, h};
        j["passes"] = nlohmann::ordered_json::array();
        for (const PassDesc& p : passes)
            j["passes"].push_back({{"name", p.name}, {"group", p.group}, {"inputs", p.inputs}, {"outputs", p.outputs}});
        j["buffers"] = nlohmann::ordered_json::array();
        for (const BufferDesc& b : buffers)
            if (contains(used, b.name))
                j["buffers"].push_back({{"name", b.name}, {"format", std::string(formatName(b.format))}, {"width", b.width},
                                        {"height", b.height}, {"part", b.part}});
        return j.dump(2) + "\n";
    }
    std::string out = "ohref passes: " + job.scene + ", quality " + qualityName(job.quality) + ", canvas " + std::to_string(job.width) +
                      "x" + std::to_string(job.height) + ", internal " + std::to_string(w) + "x" + std::to_string(h) + "\n\n";
    char line[512];
    std::snprintf(line, sizeof line, "  %-3s %-16s %-8s %s\n", "#", "pass", "group", "inputs -> outputs");
    out += line;
    for (std::size_t i = 0; i < passes.size(); ++i) {
        std::snprintf(line, sizeof line, "  %-3zu %-16s %-8s %s -> %s\n", i + 1, passes[i].name.c_str(), passes[i].group.c_str(),
                      joined(passes[i].inputs).c_str(), joined(passes[i].outputs).c_str());
        out += line;
    }
    out += "\n";
    std::snprintf(line, sizeof line, "  %-16s %-18s %-22s %s\n", "buffer", "format", "size", "EXR part");
    out += line;
    for (const BufferDesc& b : buffers) {
        if (!contains(used, b.name)) continue;
        std::snprintf(line, sizeof line, "  %-16s %-18s %-22s %s\n", b.name.c_str(), std::string(formatName(b.format)).c_str(),
                      sizeText(b).c_str(), b.part.empty() ? "(its own file, docs/passes.md)" : b.part.c_str());
        out += line;
    }
    return out;
}

}  // namespace ohref::ref
