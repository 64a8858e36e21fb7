#include "ref/golden.h"

#include "ref/atomic_file.h"
#include "ref/cpu_phase.h"
#include "ref/environment.h"
#include "ref/error.h"
#include "ref/frame_output.h"
#include "ref/ibl_cache.h"
#include "ref/job.h"
#include "ref/output.h"
#include "ref/sha256.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>

namespace ohref::ref {

namespace {

using Json = nlohmann::ordered_json;
using LayerHashes = std::vector<std::pair<std::string, std::string>>;
namespace fs = std::filesystem;

// The bytes the Frame holds for `layer` (the names of frameAovNames).
std::span<const std::byte> layerBytes(const Frame& frame, const std::string& layer) {
    const std::span<const std::byte> bytes = frameBufferBytes(frame, layer);
    OHREF_CHECK(!bytes.empty(), ("golden: frameAovNames has a layer the frame holds no bytes for: " + layer).c_str());
    return bytes;
}

// kPasses' index of a layer's pass; kPasses.size() for an unknown name (sorted last).
std::size_t passIndex(std::string_view layer) {
    const std::string_view pass = goldenLayerPass(layer);
    for (std::size_t i = 0; i < kPasses.size(); ++i)
        if (kPasses[i].name == pass) return i;
    return kPasses.size();
}

std::string lookup(const LayerHashes& hashes, const std::string& layer) {
    for (const auto& [name, hash] : hashes)
        if (name == layer) return hash;
    return {};
}

void printLine(const GoldenOptions& o, const std::string& line) {
    if (o.print) return o.print(line);
    std::printf("%s\n", line.c_str());
    std::fflush(stdout);
}

GoldenManifest loadManifest(const GoldenOptions& o) {
    const std::string path = (fs::path(o.goldenDir) / "manifest.json").string();
    return parseGoldenManifest(readFile(path), path);
}

// The scenes the options select, in manifest order; an unknown name is an error listing the known ones.
std::vector<std::size_t> selectedScenes(const GoldenManifest& m, const GoldenOptions& o) {
    std::vector<std::size_t> picked;
    for (const std::string& want : o.scenes) {
        const auto it = std::find_if(m.scenes.begin(), m.scenes.end(), [&](const GoldenScene& s) { return s.name == want; });
        if (it == m.scenes.end()) {
            std::string known;
            for (const GoldenScene& s : m.scenes) known += (known.empty() ? "" : ", ") + s.name;
            throw InputError("golden: no scene named \"" + want + "\" in the manifest (it has: " + known + ")");
        }
    }
    for (std::size_t i = 0; i < m.scenes.size(); ++i)
        if (o.scenes.empty() || std::find(o.scenes.begin(), o.scenes.end(), m.scenes[i].name) != o.scenes.end())
            picked.push_back(i);
    return picked;
}

// Why a needsShared scene cannot run here ("" when it can): the shared folder or a file of its job is absent.
std::string missingShared(const GoldenOptions& o, const Job& job) {
    const fs::path shared = o.sharedDir.empty() ? fs::path(o.goldenDir) / ".." / ".." / "shared" : fs::path(o.sharedDir);
    std::error_code ec;
    if (!fs::is_directory(shared / "assets", ec)) return (shared / "assets").lexically_normal().string() + " is absent";
    for (const std::string& file : {job.scene, job.environment})
        if (file.rfind("builtin:", 0) != 0 && !fs::exists(file, ec)) return file + " is absent";
    return {};
}

// Renders scenes one after another, keeping each loaded scene and environment for the next
// scene that names it (the golden set renders builtin:human many times); the IBL maps come from
// the IBL cache (ref/ibl_cache.h).
class GoldenRenderer {
  public:
    Frame render(const Job& job) {
        auto& scene = scenes_[job.scene];
        if (!scene) scene = std::make_unique<LoadResult>(loadScene(job.scene));
        auto& ibl = ibls_[job.environment];
        if (!ibl) ibl = iblForEnvironment(job.environment, loadEnvironment(job.environment)).maps;
        return renderFrame(scene->scene, job, ibl.get());
    }

  private:
    std::map<std::string, std::unique_ptr<LoadResult>> scenes_;
    std::map<std::string, std::shared_ptr<const shading::IblMaps>> ibls_;
};

std::string joinNames(const std::vector<std::string>& names) {
    std::string s;
    for (const std::string& n : names) s += (s.empty() ? "" : ", ") + n;
    return s;
}

// On a mismatch: the render's EXR and a JSON of the differing hashes, for inspection.
std::string writeReport(const GoldenOptions& o, const GoldenScene& scene, const Job& job, const Frame& frame,
                        const LayerHashes& actual, const GoldenDivergence& d) {
    if (o.reportDir.empty()) return {};
    std::error_code ec;
    fs::create_directories(o.reportDir, ec);
    if (ec) throw InputError(o.reportDir + ": cannot create the report folder: " + ec.message());
    const std::string exr = (fs::path(o.reportDir) / (scene.name + ".exr")).string();
    writeFrameExr(frame, job, exr, {});
    Json report = Json::object();
    report["scene"] = scene.name;
    report["firstPass"] = d.firstPass;
    Json layers = Json::array();
    for (const std::string& layer : d.changedLayers)
        layers.push_back({{"layer", layer}, {"pass", std::string(goldenLayerPass(layer))},
                          {"expected", lookup(scene.layers, layer)}, {"actual", lookup(actual, layer)}});
    report["changedLayers"] = layers;
    writeFileAtomic((fs::path(o.reportDir) / (scene.name + ".json")).string(), report.dump(2) + "\n");
    return exr;
}

// The layers of a committed reference EXR: every buffer of the frame's own size (part "frame",
// and "canvas" at low), not the shadow map and the bloom levels, whose parts would make the
// committed files several times larger (docs/golden.md); their hashes are in the manifest.
std::vector<std::string> committedAovs(const Frame& frame) {
    std::vector<std::string> aovs;
    for (const std::string& layer : frameAovNames(frame))
        if (layer != "shadow_depth" && layer.rfind("bloom_down_", 0) != 0 && layer.rfind("bloom_up_", 0) != 0)
            aovs.push_back(layer);
    return aovs;
}

double secondsSince(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

std::string_view goldenLayerPass(std::string_view layer) {
    if (layer == "hdr_color" || layer == "sss_accum" || layer == "skin_mask" || layer == "view_depth") return "forward";
    if (layer == "depth" || layer == "triangle_id") return "raster";
    if (layer == "shadow_depth") return "shadow";
    if (layer == "sss_horizontal" || layer == "sss_blurred" || layer == "hdr_sss") return "sss";
    if (layer == "hdr_bloom" || layer.rfind("bloom", 0) == 0) return "bloom";
    if (layer == "hdr_dof" || layer == "background_mask") return "dof";
    if (layer == "ldr_tonemap") return "tonemap";
    if (layer == "ldr_fxaa") return "fxaa";
    if (layer == "final") return "blit";
    return "";
}

LayerHashes frameLayerHashes(const Frame& frame) {
    LayerHashes hashes;
    for (const std::string& layer : frameAovNames(frame)) hashes.emplace_back(layer, sha256Hex(layerBytes(frame, layer)));
    return hashes;
}

GoldenDivergence compareGoldenLayers(const LayerHashes& expected, const LayerHashes& actual) {
    GoldenDivergence d;
    for (const auto& [layer, hash] : expected)
        if (lookup(actual, layer) != hash) d.changedLayers.push_back(layer);
    for (const auto& [layer, hash] : actual)
        if (lookup(expected, layer).empty()) d.changedLayers.push_back(layer);
    // kPasses order, then the frame's layer order within a pass (stable).
    std::stable_sort(d.changedLayers.begin(), d.changedLayers.end(),
                     [](const std::string& a, const std::string& b) { return passIndex(a) < passIndex(b); });
    if (!d.changedLayers.empty()) d.firstPass = std::string(goldenLayerPass(d.changedLayers.front()));
    return d;
}

GoldenManifest parseGoldenManifest(const std::string& jsonText, const std::string& path) {
    Json j;
    try {
        j = Json::parse(jsonText);
    } catch (const Json::exception& e) {
        throw InputError(path + ": malformed JSON: " + e.what());
    }
    if (!j.is_object() || !j.contains("scenes") || !j["scenes"].is_array())
        throw InputError(path + ": expected an object with an array \"scenes\"");
    GoldenManifest m;
    for (std::size_t i = 0; i < j["scenes"].size(); ++i) {
        const Json& s = j["scenes"][i];
        const std::string where = path + ": /scenes/" + std::to_string(i);
        if (!s.is_object()) throw InputError(where + ": expected an object");
        for (const auto& [key, value] : s.items())
            if (key != "name" && key != "job" && key != "needsShared" && key != "layers")
                throw InputError(where + "/" + key + ": unknown key (expected one of: name, job, needsShared, layers)");
        GoldenScene scene;
        if (!s.contains("name") || !s["name"].is_string() || s["name"].get<std::string>().empty())
            throw InputError(where + "/name: expected a non-empty string");
        if (!s.contains("job") || !s["job"].is_string()) throw InputError(where + "/job: expected a string");
        scene.name = s["name"].get<std::string>();
        scene.job = s["job"].get<std::string>();
        if (s.contains("needsShared")) {
            if (!s["needsShared"].is_boolean()) throw InputError(where + "/needsShared: expected true or false");
            scene.needsShared = s["needsShared"].get<bool>();
        }
        if (s.contains("layers")) {
            if (!s["layers"].is_object()) throw InputError(where + "/layers: expected an object of layer: sha256");
            for (const auto& [layer, hash] : s["layers"].items()) {
                if (!hash.is_string() || hash.get<std::string>().size() != 64)
                    throw InputError(where + "/layers/" + layer + ": expected 64 hex digits");
                scene.layers.emplace_back(layer, hash.get<std::string>());
            }
        }
        for (const GoldenScene& other : m.scenes)
            if (other.name == scene.name) throw InputError(where + "/name: \"" + scene.name + "\" is named twice");
        m.scenes.push_back(std::move(scene));
    }
    return m;
}

std::string goldenManifestToJson(const GoldenManifest& m) {
    Json scenes = Json::array();
    for (const GoldenScene& s : m.scenes) {
        Json layers = Json::object();
        for (const auto& [layer, hash] : s.layers) layers[layer] = hash;
        Json j = Json::object();
        j["name"] = s.name;
        j["job"] = s.job;
        j["needsShared"] = s.needsShared;
        j["layers"] = layers;
        scenes.push_back(j);
    }
    Json root = Json::object();
    root["scenes"] = scenes;
    return root.dump(2) + "\n";
}

std::vector<GoldenSceneResult> goldenCheckScenes(const GoldenOptions& o) {
    const GoldenManifest m = loadManifest(o);
    GoldenRenderer renderer;
    std::vector<GoldenSceneResult> results;
    for (std::size_t i : selectedScenes(m, o)) {
        const GoldenScene& scene = m.scenes[i];
        GoldenSceneResult r{scene.name, GoldenStatus::Match, {}, {}};
        const Job job = loadJob((fs::path(o.goldenDir) / scene.job).string());
        const std::string missing = scene.needsShared ? missingShared(o, job) : std::string();
        if (!missing.empty()) {
            r.status = GoldenStatus::Skipped;
            r.message = "golden: " + scene.name + ": skipped (needs ../shared: " + missing + ")";
            printLine(o, r.message);
            results.push_back(r);
            continue;
        }
        const auto start = std::chrono::steady_clock::now();
        const Frame frame = renderer.render(job);
        const LayerHashes actual = frameLayerHashes(frame);
        r.divergence = compareGoldenLayers(scene.layers, actual);
        char took[32];
        std::snprintf(took, sizeof took, " (%.2f s)", secondsSince(start));
        if (r.divergence.changedLayers.empty()) {
            r.message = "golden: " + scene.name + ": ok, " + std::to_string(actual.size()) + " layers" + took;
        } else {
            r.status = GoldenStatus::Mismatch;
            r.message = "golden: " + scene.name + ": MISMATCH: first divergent pass: " + r.divergence.firstPass +
                        " (layers changed: " + joinNames(r.divergence.changedLayers) + ")";
            const std::string exr = writeReport(o, scene, job, frame, actual, r.divergence);
            if (!exr.empty()) r.message += "; wrote " + exr;
            const fs::path ref = fs::path(o.goldenDir) / "refs" / (scene.name + ".exr");
            std::error_code ec;
            const std::vector<std::string> committed = committedAovs(frame);
            if (!exr.empty() && fs::exists(ref, ec) &&
                std::find(committed.begin(), committed.end(), r.divergence.changedLayers.front()) != committed.end())
                r.message += "\n  compare: ohref diff " + exr + " " + ref.string() + " --layer " +
                             r.divergence.changedLayers.front() + " --heatmap " +
                             (fs::path(o.reportDir) / (scene.name + "-" + r.divergence.changedLayers.front() + ".png")).string();
        }
        printLine(o, r.message);
        results.push_back(r);
    }
    return results;
}

std::vector<GoldenSceneResult> goldenUpdateScenes(const GoldenOptions& o) {
    GoldenManifest m = loadManifest(o);
    GoldenRenderer renderer;
    std::vector<GoldenSceneResult> results;
    const fs::path refs = fs::path(o.goldenDir) / "refs";
    for (std::size_t i : selectedScenes(m, o)) {
        GoldenScene& scene = m.scenes[i];
        GoldenSceneResult r{scene.name, GoldenStatus::Unchanged, {}, {}};
        const Job job = loadJob((fs::path(o.goldenDir) / scene.job).string());
        const std::string missing = scene.needsShared ? missingShared(o, job) : std::string();
        if (!missing.empty()) {
            r.status = GoldenStatus::Skipped;
            r.message = "golden: " + scene.name + ": skipped, hashes kept (needs ../shared: " + missing + ")";
            printLine(o, r.message);
            results.push_back(r);
            continue;
        }
        const Frame frame = renderer.render(job);
        const LayerHashes actual = frameLayerHashes(frame);
        r.divergence = compareGoldenLayers(scene.layers, actual);
        // A scene new to the manifest gets one line, not one per layer.
        for (const std::string& layer : scene.layers.empty() ? std::vector<std::string>{} : r.divergence.changedLayers) {
            const bool was = !lookup(scene.layers, layer).empty(), is = !lookup(actual, layer).empty();
            printLine(o, "golden: " + scene.name + ": " + layer + " (" + std::string(goldenLayerPass(layer)) + "): " +
                             (was && is ? "changed" : was ? "removed" : "new"));
        }
        scene.layers = actual;
        if (!scene.needsShared) {
            std::error_code ec;
            fs::create_directories(refs, ec);
            if (ec) throw InputError(refs.string() + ": cannot create: " + ec.message());
            writeFrameExr(frame, job, (refs / (scene.name + ".exr")).string(), committedAovs(frame));
            writePng((refs / (scene.name + ".png")).string(), frame.buffers.finalImage);
        }
        r.status = r.divergence.changedLayers.empty() ? GoldenStatus::Unchanged : GoldenStatus::Updated;
        r.message = "golden: " + scene.name + ": " +
                    (r.divergence.changedLayers.empty()
                         ? std::string("unchanged")
                         : std::to_string(r.divergence.changedLayers.size()) + " layers changed, first pass " +
                               r.divergence.firstPass);
        printLine(o, r.message);
        results.push_back(r);
    }
    writeFileAtomic((fs::path(o.goldenDir) / "manifest.json").string(), goldenManifestToJson(m));
    return results;
}

int goldenCheck(const GoldenOptions& o) {
    const auto start = std::chrono::steady_clock::now();
    const std::vector<GoldenSceneResult> results = goldenCheckScenes(o);
    int matched = 0, mismatched = 0, skipped = 0;
    for (const GoldenSceneResult& r : results)
        (r.status == GoldenStatus::Mismatch ? mismatched : r.status == GoldenStatus::Skipped ? skipped : matched)++;
    char line[160];
    std::snprintf(line, sizeof line, "golden: %d match, %d differ, %d skipped (%.1f s)", matched, mismatched, skipped,
                  secondsSince(start));
    printLine(o, line);
    return mismatched > 0 ? 1 : 0;
}

int goldenUpdate(const GoldenOptions& o) {
    const std::vector<GoldenSceneResult> results = goldenUpdateScenes(o);
    int changed = 0;
    for (const GoldenSceneResult& r : results) changed += r.status == GoldenStatus::Updated ? 1 : 0;
    printLine(o, "golden: " + std::to_string(changed) + " of " + std::to_string(results.size()) +
                     " scenes changed; manifest written");
    return 0;
}

}  // namespace ohref::ref
