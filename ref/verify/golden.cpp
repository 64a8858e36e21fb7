#include "ref/verify/golden.h"

#include "ref/io/atomic_file.h"
#include "ref/pose/cpu_phase.h"
#include "ref/scene/environment.h"
#include "ref/io/error.h"
#include "ref/frame/frame_output.h"
#include "ref/frame/ibl_cache.h"
#include "ref/frame/profile.h"
#include "ref/scene/job.h"
#include "ref/io/json_reader.h"
#include "ref/io/output.h"
#include "ref/io/sha256.h"
#include "ref/io/stopwatch.h"
#include "ref/io/text.h"
#include "ref/verify/golden_html.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <tuple>

namespace ohref::ref {

namespace {

using Json = JsonReader::Json;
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

void printLine(const std::function<void(const std::string&)>& print, const std::string& line) {
    if (print) return print(line);
    std::printf("%s\n", line.c_str());
    std::fflush(stdout);
}

void printLine(const GoldenOptions& o, const std::string& line) { printLine(o.print, line); }

std::string manifestPath(const GoldenOptions& o) { return (fs::path(o.goldenDir) / "manifest.json").string(); }

GoldenManifest loadManifest(const GoldenOptions& o, std::string* sha256 = nullptr) {
    const std::string path = manifestPath(o);
    const std::string text = readFile(path);
    if (sha256) *sha256 = sha256Hex(text);
    return parseGoldenManifest(text, path);
}

// --report: the folder for a mismatching scene's files, and the JSON report's path (both "" without --report).
bool reportIsFile(const GoldenOptions& o) { return fs::path(o.reportDir).extension() == ".json"; }
std::string reportFolder(const GoldenOptions& o) {
    if (!reportIsFile(o)) return o.reportDir;
    const fs::path parent = fs::path(o.reportDir).parent_path();
    return parent.empty() ? std::string(".") : parent.string();
}
std::string reportJsonPath(const GoldenOptions& o) {
    if (o.reportDir.empty()) return {};
    return reportIsFile(o) ? o.reportDir : (fs::path(o.reportDir) / "report.json").string();
}

void createFolder(const std::string& folder) {
    std::error_code ec;
    fs::create_directories(folder, ec);
    if (ec) throw InputError(folder + ": cannot create the report folder: " + ec.message());
}

// The scenes the options select, in manifest order; an unknown name is an error listing the known ones.
std::vector<std::size_t> selectedScenes(const GoldenManifest& m, const GoldenOptions& o) {
    if (m.scenes.empty())
        throw InputError(manifestPath(o) + ": lists no scene: a golden check of nothing would pass without checking anything");
    std::vector<std::size_t> picked;
    for (const std::string& want : o.scenes) {
        const auto it = std::find_if(m.scenes.begin(), m.scenes.end(), [&](const GoldenScene& s) { return s.name == want; });
        if (it == m.scenes.end()) {
            std::vector<std::string> known;
            for (const GoldenScene& s : m.scenes) known.push_back(s.name);
            throw InputError("golden: no scene named \"" + want + "\" in the manifest (it has: " + joinNames(known) + ")");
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
// the IBL cache (ref/frame/ibl_cache.h).
class GoldenRenderer {
  public:
    Frame render(const Job& job) {
        // The scene's implementation profile for its IBL maps and its frame (docs/profiles.md).
        const ProfileScope profile(jobProfile(job));
        // One loaded scene per file and load setting (docs/job.md `skinning`, `textures`).
        auto& scene = scenes_[{job.scene, job.skinning.normalizeWeights, job.textures}];
        if (!scene) scene = std::make_unique<LoadResult>(loadScene(job));
        auto& ibl = ibls_[{job.environment, job.profile}];  // the maps depend on the fp16 store rules
        if (!ibl) ibl = iblForEnvironment(job.environment, loadEnvironment(job.environment)).maps;
        return renderFrame(scene->scene, job, ibl.get());
    }

  private:
    std::map<std::tuple<std::string, bool, TextureEncoding>, std::unique_ptr<LoadResult>> scenes_;
    std::map<std::pair<std::string, std::string>, std::shared_ptr<const shading::IblMaps>> ibls_;
};

// On a mismatch: the render's EXR and a JSON of the differing hashes, for inspection.
std::string writeReport(const GoldenOptions& o, const GoldenScene& scene, const Job& job, const Frame& frame,
                        const LayerHashes& actual, const GoldenDivergence& d) {
    const std::string folder = o.reportDir.empty() ? o.exrFolder : reportFolder(o);
    if (folder.empty()) return {};
    createFolder(folder);
    const std::string exr = (fs::path(folder) / (scene.name + ".exr")).string();
    writeFrameExr(frame, job, exr, {});
    if (o.reportDir.empty()) return exr;  // only the web page report's copy
    Json report = Json::object();
    report["scene"] = scene.name;
    report["firstPass"] = d.firstPass;
    Json layers = Json::array();
    for (const std::string& layer : d.changedLayers)
        layers.push_back({{"layer", layer}, {"pass", std::string(goldenLayerPass(layer))},
                          {"expected", lookup(scene.layers, layer)}, {"actual", lookup(actual, layer)}});
    report["changedLayers"] = layers;
    writeFileAtomic((fs::path(reportFolder(o)) / (scene.name + ".json")).string(), report.dump(2) + "\n");
    return exr;
}

// The layers of a committed reference EXR: every buffer of the frame's own size (part `frame`,
// and `canvas` at low), not the shadow map and the bloom levels, whose parts would make the
// committed files several times larger (docs/golden.md); their hashes are in the manifest.
std::vector<std::string> committedAovs(const Frame& frame) {
    std::vector<std::string> aovs;
    for (const std::string& layer : frameAovNames(frame)) {
        const BufferSize size = bufferRow(*findBufferId(layer)).size;
        if (size != BufferSize::ShadowMap && size != BufferSize::BloomLevel) aovs.push_back(layer);
    }
    return aovs;
}

bool anyMismatch(const std::vector<GoldenSceneResult>& results) {
    return std::any_of(results.begin(), results.end(), [](const GoldenSceneResult& r) { return r.status == GoldenStatus::Mismatch; });
}

// Why `results` prove nothing, "" when some scene was rendered and compared: no scene at all,
// or every one skipped (docs/golden.md "When a check proves nothing").
std::string nothingChecked(const std::vector<GoldenSceneResult>& results) {
    if (std::any_of(results.begin(), results.end(), [](const GoldenSceneResult& r) { return r.status != GoldenStatus::Skipped; }))
        return {};
    if (results.empty()) return "no scene";
    return results.size() == 1 ? "its one scene was skipped" : "all " + std::to_string(results.size()) + " scenes were skipped";
}

}  // namespace

std::string_view goldenLayerPass(std::string_view layer) {
    // The group of the pass that writes it (posed_vertices is no layer).
    const std::optional<BufferId> id = findBufferId(layer);
    if (!id || *id == BufferId::PosedVertices) return "";
    return groupName(passRow(bufferWriter(*id)).group);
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
    const JsonReader r(path, jsonText);
    const Json& j = r.root();
    const Json* scenes = j.is_object() ? jsonFind(j, "scenes") : nullptr;
    if (!scenes || !scenes->is_array()) r.fail("", "expected an object with an array \"scenes\"");
    GoldenManifest m;
    for (std::size_t i = 0; i < scenes->size(); ++i) {
        const std::string where = jsonChild("/scenes", i);
        const Json& s = r.object((*scenes)[i], where, {"name", "job", "needsShared", "layers"});
        GoldenScene scene;
        scene.name = r.nonEmptyString(r.required(s, where, "name"), where + "/name");
        scene.job = r.string(r.required(s, where, "job"), where + "/job");
        if (const Json* x = jsonFind(s, "needsShared")) scene.needsShared = r.boolean(*x, where + "/needsShared");
        if (const Json* x = jsonFind(s, "layers")) {
            if (!x->is_object()) r.fail(where + "/layers", "expected an object of layer: sha256, got " + jsonCompact(*x));
            for (const auto& [layer, hash] : x->items()) {
                if (!hash.is_string() || hash.get<std::string>().size() != 64)
                    r.fail(jsonChild(where + "/layers", layer), "expected 64 hex digits");
                scene.layers.emplace_back(layer, hash.get<std::string>());
            }
        }
        for (const GoldenScene& other : m.scenes)
            if (other.name == scene.name) r.fail(where + "/name", "\"" + scene.name + "\" is named twice");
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
    GoldenReport report{manifestPath(o), {}, o.shard, 0, {}};
    const GoldenManifest m = loadManifest(o, &report.manifestSha256);
    const std::vector<std::size_t> selected = selectedScenes(m, o);
    report.selectedCount = selected.size();
    GoldenRenderer renderer;
    std::vector<GoldenSceneResult> results;
    for (std::size_t position = 0; position < selected.size(); ++position) {
        if (!inShard(position, o.shard)) continue;
        const GoldenScene& scene = m.scenes[selected[position]];
        GoldenSceneResult r{scene.name, GoldenStatus::Match, {}, {}, position, {}, {}};
        const Job job = loadJob((fs::path(o.goldenDir) / scene.job).string());
        const std::string missing = scene.needsShared ? missingShared(o, job) : std::string();
        if (!missing.empty()) {
            r.status = GoldenStatus::Skipped;
            r.skipReason = "needs ../shared: " + missing;
            r.message = "golden: " + scene.name + ": skipped (" + r.skipReason + ")";
            printLine(o, r.message);
            results.push_back(r);
            continue;
        }
        const Stopwatch watch;
        const Frame frame = renderer.render(job);
        const LayerHashes actual = frameLayerHashes(frame);
        r.divergence = compareGoldenLayers(scene.layers, actual);
        char took[32];
        std::snprintf(took, sizeof took, " (%.2f s)", watch.seconds());
        if (r.divergence.changedLayers.empty()) {
            // The time is printed, not kept: the JSON report holds no times.
            r.message = "golden: " + scene.name + ": ok, " + std::to_string(actual.size()) + " layers";
            printLine(o, r.message + took);
        } else {
            r.status = GoldenStatus::Mismatch;
            r.message = "golden: " + scene.name + ": MISMATCH: first divergent pass: " + r.divergence.firstPass +
                        " (layers changed: " + joinNames(r.divergence.changedLayers) + ")";
            r.exr = writeReport(o, scene, job, frame, actual, r.divergence);
            const std::string exr = o.reportDir.empty() ? std::string() : r.exr;
            if (!exr.empty()) r.message += "; wrote " + exr;
            const fs::path ref = fs::path(o.goldenDir) / "refs" / (scene.name + ".exr");
            std::error_code ec;
            const std::vector<std::string> committed = committedAovs(frame);
            if (!exr.empty() && fs::exists(ref, ec) &&
                std::find(committed.begin(), committed.end(), r.divergence.changedLayers.front()) != committed.end())
                r.message += "\n  compare: ohref diff " + exr + " " + ref.string() + " --layer " +
                             r.divergence.changedLayers.front() + " --heatmap " +
                             (fs::path(reportFolder(o)) / (scene.name + "-" + r.divergence.changedLayers.front() + ".png")).string();
            printLine(o, r.message);
        }
        results.push_back(r);
    }
    // A folder report gets report.json only beside mismatch files; a .json report is always written.
    std::error_code ec;
    if (!o.reportDir.empty() && (reportIsFile(o) || fs::is_directory(o.reportDir, ec))) {
        if (reportIsFile(o)) createFolder(reportFolder(o));
        report.scenes = results;
        writeFileAtomic(reportJsonPath(o), goldenReportToJson(report));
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
        GoldenSceneResult r{scene.name, GoldenStatus::Unchanged, {}, {}, 0, {}, {}};
        const Job job = loadJob((fs::path(o.goldenDir) / scene.job).string());
        const std::string missing = scene.needsShared ? missingShared(o, job) : std::string();
        if (!missing.empty()) {
            r.status = GoldenStatus::Skipped;
            r.skipReason = "needs ../shared: " + missing;
            r.message = "golden: " + scene.name + ": skipped, hashes kept (" + r.skipReason + ")";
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

std::string goldenSummary(const std::vector<GoldenSceneResult>& results) {
    int matched = 0, mismatched = 0, skipped = 0;
    std::vector<std::string> reasons;  // distinct, in order of first appearance
    for (const GoldenSceneResult& r : results) {
        (r.status == GoldenStatus::Mismatch ? mismatched : r.status == GoldenStatus::Skipped ? skipped : matched)++;
        const std::string reason = r.skipReason.empty() ? std::string("no reason recorded") : r.skipReason;
        if (r.status == GoldenStatus::Skipped && std::find(reasons.begin(), reasons.end(), reason) == reasons.end())
            reasons.push_back(reason);
    }
    return "golden: " + std::to_string(matched) + " match, " + std::to_string(mismatched) + " differ, " +
           std::to_string(skipped) + " skipped" + (reasons.empty() ? "" : " (" + joinNames(reasons, "; ") + ")");
}

int goldenCheck(const GoldenOptions& o) {
    const Stopwatch watch;
    const std::vector<GoldenSceneResult> results = o.htmlDir.empty() ? goldenCheckScenes(o) : goldenCheckScenesWithHtml(o);
    char took[32];
    std::snprintf(took, sizeof took, " (%.1f s)", watch.seconds());
    printLine(o, goldenSummary(results) + took);
    if (anyMismatch(results)) return 1;
    const std::string nothing = nothingChecked(results);
    if (nothing.empty()) return 0;
    // One shard of several may render nothing (more shards than scenes, or only skipped scenes
    // in it); `golden merge` then judges all shards together.
    if (o.shard.count > 1) {
        printLine(o, "golden: shard " + shardLabel(o.shard) + " rendered no scene (" + nothing +
                         "); `golden merge` of all the shards' reports gives the verdict");
        return 0;
    }
    printLine(o, "golden: FAIL: no scene was rendered (" + nothing + "): a check that compares nothing does not pass");
    return 1;
}

int goldenUpdate(const GoldenOptions& o) {
    const std::vector<GoldenSceneResult> results = goldenUpdateScenes(o);
    int changed = 0;
    for (const GoldenSceneResult& r : results) changed += r.status == GoldenStatus::Updated ? 1 : 0;
    printLine(o, "golden: " + std::to_string(changed) + " of " + std::to_string(results.size()) +
                     " scenes changed; manifest written");
    return 0;
}

namespace {

const char* statusName(GoldenStatus status) {
    switch (status) {
        case GoldenStatus::Match: return "match";
        case GoldenStatus::Mismatch: return "mismatch";
        case GoldenStatus::Skipped: return "skipped";
        default: break;
    }
    OHREF_CHECK(false, "golden report: only check results (match, mismatch, skipped) go into a report");
    return "";
}

// A report's fields, all required, through the strict reader (ref/io/json_reader.h): every
// problem names the file and the JSON place.
std::string stringAt(const JsonReader& r, const Json& object, const std::string& where, std::string_view key) {
    return r.string(r.required(object, where, key), jsonChild(where, key));
}

std::size_t countAt(const JsonReader& r, const Json& object, const std::string& where, std::string_view key) {
    return r.wholeNumber(r.required(object, where, key), jsonChild(where, key));
}

std::vector<std::string> stringsAt(const JsonReader& r, const Json& object, const std::string& where, std::string_view key) {
    const std::string at = jsonChild(where, key);
    const Json& array = r.array(r.required(object, where, key), at, "an array of strings");
    std::vector<std::string> strings;
    for (std::size_t i = 0; i < array.size(); ++i) strings.push_back(r.string(array[i], jsonChild(at, i)));
    return strings;
}

GoldenSceneResult parseReportScene(const JsonReader& reader, const Json& j, const std::string& where) {
    reader.object(j, where, {"name", "position", "status", "firstPass", "changedLayers", "message", "skipReason", "exr"});
    GoldenSceneResult r;
    r.name = stringAt(reader, j, where, "name");
    r.position = countAt(reader, j, where, "position");
    const std::string status = stringAt(reader, j, where, "status");
    if (status == "match") r.status = GoldenStatus::Match;
    else if (status == "mismatch") r.status = GoldenStatus::Mismatch;
    else if (status == "skipped") r.status = GoldenStatus::Skipped;
    else reader.fail(where + "/status", "\"" + status + "\": expected match, mismatch or skipped");
    r.divergence.firstPass = stringAt(reader, j, where, "firstPass");
    r.divergence.changedLayers = stringsAt(reader, j, where, "changedLayers");
    r.message = stringAt(reader, j, where, "message");
    if (jsonFind(j, "skipReason")) r.skipReason = stringAt(reader, j, where, "skipReason");
    // The EXR's file name, beside the report: found from the report's folder.
    if (const std::string exr = jsonFind(j, "exr") ? stringAt(reader, j, where, "exr") : ""; !exr.empty())
        r.exr = fs::path(exr).filename() == exr ? (fs::path(reader.file()).parent_path() / exr).string()
                                                : (reader.fail(where + "/exr", "\"" + exr + "\": expected a file name beside the report"), "");
    return r;
}

// "a.json (shard 1/4)", for errors of merge.
std::string reportName(const std::string& path, const GoldenReport& report) {
    return path + " (shard " + shardLabel(report.shard) + ")";
}

}  // namespace

std::string goldenReportToJson(const GoldenReport& report) {
    Json selected = Json::array(), scenes = Json::array();
    for (const GoldenSceneResult& r : report.scenes) {
        selected.push_back(r.name);
        Json scene = Json::object();
        scene["name"] = r.name;
        scene["position"] = r.position;
        scene["status"] = statusName(r.status);
        scene["firstPass"] = r.divergence.firstPass;
        scene["changedLayers"] = r.divergence.changedLayers;
        scene["message"] = r.message;
        if (r.status == GoldenStatus::Skipped) scene["skipReason"] = r.skipReason;
        if (!r.exr.empty()) scene["exr"] = fs::path(r.exr).filename().string();
        scenes.push_back(scene);
    }
    Json root = Json::object();
    root["manifest"] = report.manifest;
    root["manifestSha256"] = report.manifestSha256;
    root["shard"] = {{"index", report.shard.index}, {"count", report.shard.count}};
    root["selectedCount"] = report.selectedCount;
    root["selected"] = selected;
    root["scenes"] = scenes;
    return root.dump(2) + "\n";
}

GoldenReport parseGoldenReport(const std::string& jsonText, const std::string& path) {
    const JsonReader r(path, jsonText);
    if (!r.root().is_object()) r.fail("", "expected a golden check report (a JSON object)");
    const Json& j = r.object(r.root(), "", {"manifest", "manifestSha256", "shard", "selectedCount", "selected", "scenes"});
    GoldenReport report;
    report.manifest = stringAt(r, j, "", "manifest");
    report.manifestSha256 = stringAt(r, j, "", "manifestSha256");
    const Json& shard = r.object(r.required(j, "", "shard"), "/shard", {"index", "count"});
    const std::size_t index = countAt(r, shard, "/shard", "index"), count = countAt(r, shard, "/shard", "count");
    if (count < 1 || index >= count || count > static_cast<std::size_t>(std::numeric_limits<int>::max()))
        r.fail("/shard", "expected 0 <= index < count, got " + std::to_string(index) + "/" + std::to_string(count));
    report.shard = Shard{static_cast<int>(index), static_cast<int>(count)};
    report.selectedCount = countAt(r, j, "", "selectedCount");
    const std::vector<std::string> selected = stringsAt(r, j, "", "selected");
    const Json& scenes = r.array(r.required(j, "", "scenes"), "/scenes");
    for (std::size_t i = 0; i < scenes.size(); ++i) report.scenes.push_back(parseReportScene(r, scenes[i], jsonChild("/scenes", i)));

    // The scenes are exactly the shard's positions of the selection, in order, as `selected` names them.
    std::size_t expected = 0;
    for (std::size_t p = 0; p < report.selectedCount; ++p) expected += inShard(p, report.shard) ? 1 : 0;
    if (report.scenes.size() != expected || selected.size() != expected)
        r.fail("/scenes", "shard " + shardLabel(report.shard) + " of " + std::to_string(report.selectedCount) +
                              " selected scenes holds " + std::to_string(expected) + ", but the report has " +
                              std::to_string(report.scenes.size()) + " scenes and " + std::to_string(selected.size()) +
                              " selected");
    for (std::size_t i = 0; i < report.scenes.size(); ++i) {
        const std::string at = jsonChild("/scenes", i);
        if (report.scenes[i].position != index + i * count)
            r.fail(at + "/position", "expected " + std::to_string(index + i * count) + " (shard " + shardLabel(report.shard) +
                                         "), got " + std::to_string(report.scenes[i].position));
        if (report.scenes[i].name != selected[i])
            r.fail(at + "/name", "\"" + report.scenes[i].name + "\" but /selected/" + std::to_string(i) + " is \"" +
                                     selected[i] + "\"");
    }
    return report;
}

GoldenReport mergeGoldenReports(const std::vector<GoldenReport>& reports, const std::vector<std::string>& paths) {
    OHREF_CHECK(reports.size() == paths.size(), "golden merge: one path per report");
    if (reports.empty()) throw InputError("golden merge: no report files given");
    const GoldenReport& first = reports.front();
    const int count = first.shard.count;
    std::vector<std::size_t> fileOfIndex(static_cast<std::size_t>(count), reports.size());
    std::map<std::string, std::size_t> fileOfScene;
    std::vector<const GoldenSceneResult*> slots(first.selectedCount, nullptr);
    for (std::size_t f = 0; f < reports.size(); ++f) {
        const GoldenReport& r = reports[f];
        const std::string name = reportName(paths[f], r), firstName = reportName(paths[0], first);
        // One check: the same manifest bytes, the same selection, the same count.
        if (r.manifestSha256 != first.manifestSha256)
            throw InputError("golden merge: " + name + " checked " + r.manifest + " (sha256 " + r.manifestSha256.substr(0, 12) +
                             "...) but " + firstName + " checked " + first.manifest + " (sha256 " +
                             first.manifestSha256.substr(0, 12) + "...): the shards must check one manifest");
        if (r.shard.count != count)
            throw InputError("golden merge: " + name + " and " + firstName + " disagree on the shard count");
        if (r.selectedCount != first.selectedCount)
            throw InputError("golden merge: " + name + " selected " + std::to_string(r.selectedCount) + " scenes but " +
                             firstName + " selected " + std::to_string(first.selectedCount) +
                             ": the shards must check the same scenes");
        std::size_t& owner = fileOfIndex[static_cast<std::size_t>(r.shard.index)];
        if (owner != reports.size())
            throw InputError("golden merge: shard " + shardLabel(r.shard) + " is given twice: in " + paths[owner] +
                             " and in " + paths[f]);
        owner = f;
        for (const GoldenSceneResult& scene : r.scenes) {
            const auto [it, isNew] = fileOfScene.emplace(scene.name, f);
            if (!isNew)
                throw InputError("golden merge: " + name + ": scene " + scene.name + " is also in " +
                                 reportName(paths[it->second], reports[it->second]));
            if (scene.position >= slots.size() || slots[scene.position])
                throw InputError("golden merge: " + name + ": scene " + scene.name + " is at position " +
                                 std::to_string(scene.position) + ", outside the selection or taken by another scene");
            slots[scene.position] = &scene;
        }
    }
    for (int i = 0; i < count; ++i)
        if (fileOfIndex[static_cast<std::size_t>(i)] == reports.size())
            throw InputError("golden merge: no report of shard " + shardLabel({i, count}) + " among the " +
                             std::to_string(reports.size()) + " files given");

    GoldenReport merged{first.manifest, first.manifestSha256, Shard{}, first.selectedCount, {}};
    for (std::size_t p = 0; p < slots.size(); ++p) {
        if (!slots[p]) throw InputError("golden merge: no report holds position " + std::to_string(p) + " of the selection");
        merged.scenes.push_back(*slots[p]);
    }
    return merged;
}

int goldenMerge(const std::vector<std::string>& reportFiles, std::function<void(const std::string&)> print) {
    GoldenOptions options;
    options.print = std::move(print);
    return goldenMerge(reportFiles, options);
}

int goldenMerge(const std::vector<std::string>& reportFiles, const GoldenOptions& options) {
    const auto& print = options.print;
    std::vector<GoldenReport> reports;
    for (const std::string& path : reportFiles) reports.push_back(parseGoldenReport(readFile(path), path));
    const GoldenReport merged = mergeGoldenReports(reports, reportFiles);
    if (!options.htmlDir.empty()) writeGoldenHtml(options, merged.scenes, "ohref golden merge");
    for (const GoldenSceneResult& r : merged.scenes) printLine(print, r.message);
    printLine(print, goldenSummary(merged.scenes));
    if (anyMismatch(merged.scenes)) return 1;
    const std::string nothing = nothingChecked(merged.scenes);
    if (nothing.empty()) return 0;
    printLine(print, "golden: FAIL: the " + std::to_string(reports.size()) + " shards together rendered no scene (" + nothing +
                         "): a check that compares nothing does not pass");
    return 1;
}

}  // namespace ohref::ref
