#include "ref/verify/golden.h"

#include "ref/io/atomic_file.h"
#include "ref/pose/cpu_phase.h"
#include "ref/pose/pose_stream.h"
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
    std::vector<std::string> files{job.environment};
    for (const CharacterDesc& c : jobCharacters(job)) files.push_back(c.scene);
    for (const std::string& file : files)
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
        auto& ibl = ibls_[{job.environment, job.profile}];  // the maps depend on the fp16 store rules
        if (!ibl) ibl = iblForEnvironment(job.environment, loadEnvironment(job.environment)).maps;
        return renderFrame(scenes(job).characters, job, ibl.get());
    }

    // One loaded set of scenes per list of files, levels of detail and load setting
    // (docs/job.md `characters`, `lod`, `skinning`, `textures`).
    const JobScenes& scenes(const Job& job) {
        const ProfileScope profile(jobProfile(job));
        std::string files;
        for (const CharacterDesc& c : jobCharacters(job)) files += c.scene + '\n' + std::to_string(c.lod) + '\n';
        auto& loaded = scenes_[{files, job.skinning.normalizeWeights, job.textures}];
        if (!loaded) loaded = std::make_unique<JobScenes>(loadJobScenes(job));
        return *loaded;
    }

  private:
    std::map<std::tuple<std::string, bool, TextureEncoding>, std::unique_ptr<JobScenes>> scenes_;
    std::map<std::pair<std::string, std::string>, std::shared_ptr<const shading::IblMaps>> ibls_;
};

// The scene's job; a pose stream scene's job takes the pose its frame selects from its stream, as
// `ohref render --frames --poses` does (ref/pose/pose_stream.h).
Job goldenJob(const GoldenOptions& o, const GoldenScene& scene, GoldenRenderer& renderer) {
    Job job = loadJob((fs::path(o.goldenDir) / scene.job).string());
    if (scene.poses.empty()) return job;
    const std::string path = (fs::path(o.goldenDir) / scene.poses).string();
    const auto stream = std::make_shared<const PoseStream>(loadPoseStream(path, streamCharacters(job, renderer.scenes(job).characters)));
    stream->checkOrder(scene.posesHoldLast);  // a scene that holds does so on purpose: its warnings are not printed
    const PoseSelection s = stream->selectFrame(scene.frame, 1, scene.fps, scene.posesHoldLast);
    giveStreamPoses(job, stream, s.entry);
    return job;
}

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
        const Json& s = r.object((*scenes)[i], where, {"name", "job", "needsShared", "poses", "frame", "fps", "posesHoldLast", "layers"});
        GoldenScene scene;
        scene.name = r.nonEmptyString(r.required(s, where, "name"), where + "/name");
        scene.job = r.string(r.required(s, where, "job"), where + "/job");
        if (const Json* x = jsonFind(s, "needsShared")) scene.needsShared = r.boolean(*x, where + "/needsShared");
        if (const Json* x = jsonFind(s, "poses")) {
            scene.poses = r.nonEmptyString(*x, where + "/poses");
            scene.frame = r.integerIn(r.required(s, where, "frame", "the frame whose pose the stream gives"), where + "/frame", 0,
                                      std::numeric_limits<int>::max());
            if (const Json* f = jsonFind(s, "fps")) scene.fps = r.numberAtLeast(*f, where + "/fps", 0.0, true);
            if (const Json* h = jsonFind(s, "posesHoldLast")) scene.posesHoldLast = r.boolean(*h, where + "/posesHoldLast");
        } else {
            for (const char* key : {"frame", "fps", "posesHoldLast"})
                if (jsonFind(s, key)) r.fail(jsonChild(where, key), "needs \"poses\" (a pose stream scene's keys)");
        }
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
        if (!s.poses.empty()) {
            j["poses"] = s.poses;
            j["frame"] = s.frame;
            j["fps"] = s.fps;
            j["posesHoldLast"] = s.posesHoldLast;
        }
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
        const Job plain = loadJob((fs::path(o.goldenDir) / scene.job).string());
        const std::string missing = scene.needsShared ? missingShared(o, plain) : std::string();
        if (!missing.empty()) {
            r.status = GoldenStatus::Skipped;
            r.skipReason = "needs ../shared: " + missing;
            r.message = "golden: " + scene.name + ": skipped (" + r.skipReason + ")";
            printLine(o, r.message);
            results.push_back(r);
            continue;
        }
        const Stopwatch watch;
        const Job job = goldenJob(o, scene, renderer);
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
        const Job plain = loadJob((fs::path(o.goldenDir) / scene.job).string());
        const std::string missing = scene.needsShared ? missingShared(o, plain) : std::string();
        if (!missing.empty()) {
            r.status = GoldenStatus::Skipped;
            r.skipReason = "needs ../shared: " + missing;
            r.message = "golden: " + scene.name + ": skipped, hashes kept (" + r.skipReason + ")";
            printLine(o, r.message);
            results.push_back(r);
            continue;
        }
        const Job job = goldenJob(o, scene, renderer);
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
