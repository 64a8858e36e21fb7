// ref/verify/golden.h: the golden set (golden/, docs/golden.md): reference scenes kept bit-exact.
//
// golden/manifest.json lists scenes; each names a job file (relative to the golden folder) and
// holds, per layer of the frame (frameAovNames: every buffer, the shadow map and bloom levels
// included), the SHA-256 (ref/io/sha256.h) of the layer's pixel bytes exactly as the Frame holds
// them: Rgba16f/Rgb16f as their half bits, masks as uint8, view depth as float32, depth,
// triangle_id and shadow_depth as uint32 codes, LDR images as RGBA8, in row order, host byte
// order (little endian on every machine ohref builds on). Hashing the Frame, not the EXR file,
// makes the hashes independent of EXR compression and of the float conversions of the writer.
//
// goldenCheck renders every scene and compares; a mismatch names the FIRST pass in kPasses order
// whose buffer changed (the earliest divergence is the one to look at) and writes the render's
// EXR into the report folder. goldenUpdate re-renders and rewrites the hashes and, for scenes
// that need no ../shared, golden/refs/NAME.exr and NAME.png. Scenes that need ../shared are
// skipped, saying so, when their files are absent. Not here: image diffs (ohref diff).
//
// Never a silent pass (docs/golden.md "When a check proves nothing"): a manifest without scenes
// is an InputError, and a check (or the merge of a sharded check's reports) in which no scene
// was rendered fails; only one shard of a sharded check may render nothing on its own.
//
// Sharding (docs/batches.md): a check can take one shard (ref/verify/shard.h) of the selected
// scenes, by position in manifest order, and writes a JSON report (GoldenReport) that holds no
// times, so a report is a function of the manifest, the code and the options. goldenMerge checks
// that a set of shard reports is complete (one per index, the same manifest, no scene twice) and
// interleaves them back into manifest order: merging the N shard reports gives exactly the
// report of the unsharded check.
#pragma once

#include "ref/frame/frame.h"
#include "ref/verify/shard.h"

#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace ohref::ref {

struct GoldenOptions {
    std::string goldenDir = "golden";
    std::vector<std::string> scenes;  // empty: all; an unknown name is an InputError
    // Where a mismatching scene's EXR and JSON go; empty: nothing written. A path ending in .json
    // is the check's JSON report (GoldenReport), always written, with the mismatch files in its
    // folder. Any other path is the folder itself, which also gets report.json when it exists (a
    // mismatch creates it; a check that matches creates nothing).
    std::string reportDir;
    std::string sharedDir;  // the ../shared folder; empty: <goldenDir>/../../shared
    Shard shard;            // goldenCheck only: this share of the selected scenes; 0/1: all of them
    // goldenCheck and goldenMerge: the web page report's folder (ref/verify/golden_html.h); "": none.
    std::string htmlDir;
    // Where a mismatching scene's EXR goes when reportDir is "" (the web page report's folder
    // being written); "": not written. Not named in the messages.
    std::string exrFolder;
    std::function<void(const std::string&)> print;  // one message per call (a mismatch adds a second line); empty: stdout
};

// One manifest entry.
struct GoldenScene {
    GoldenScene() = default;
    // A scene of the job's own pose (`{"name", "jobs/name.json", false, {}}`); the stream keys by name.
    GoldenScene(std::string name_, std::string job_, bool needsShared_ = false,
                std::vector<std::pair<std::string, std::string>> layers_ = {})
        : name(std::move(name_)), job(std::move(job_)), needsShared(needsShared_), layers(std::move(layers_)) {}
    std::string name;
    std::string job;  // relative to the golden folder
    bool needsShared = false;
    std::vector<std::pair<std::string, std::string>> layers;  // (layer, sha256 hex), in frame order
    // A scene driven by a pose stream (docs/golden.md "Pose stream scenes"): the stream file
    // (relative to the golden folder, ref/pose/pose_stream.h) and the frame whose pose renders, as
    // `ohref render --frames F:F --poses FILE --fps FPS` picks it. "": the job's own pose.
    std::string poses;
    int frame = 0;
    double fps = 24.0;
    bool posesHoldLast = false;
};

struct GoldenManifest {
    std::vector<GoldenScene> scenes;
};

// Throws InputError naming the file and the place on any problem.
GoldenManifest parseGoldenManifest(const std::string& jsonText, const std::string& path);
// Deterministic: keys in a fixed order, 2-space indent, trailing newline.
std::string goldenManifestToJson(const GoldenManifest& manifest);

// The pass of kPasses that writes `layer` (`hdr_color` → `forward`, `bloom_up_2` → `bloom`),
// or "" for a name that is no layer.
std::string_view goldenLayerPass(std::string_view layer);

// (layer, sha256 hex) for every layer of frameAovNames(frame), in that order.
std::vector<std::pair<std::string, std::string>> frameLayerHashes(const Frame& frame);

struct GoldenDivergence {
    std::string firstPass;                  // "" when nothing differs
    std::vector<std::string> changedLayers;  // in kPasses order: changed, missing or new layers
};

// Compares a render's hashes with the manifest's.
GoldenDivergence compareGoldenLayers(const std::vector<std::pair<std::string, std::string>>& expected,
                                     const std::vector<std::pair<std::string, std::string>>& actual);

enum class GoldenStatus { Match, Mismatch, Skipped, Updated, Unchanged };

struct GoldenSceneResult {
    std::string name;
    GoldenStatus status = GoldenStatus::Match;
    GoldenDivergence divergence;
    std::string message;       // the line printed for the scene, less the render time printed after "ok"
    std::size_t position = 0;  // among the selected scenes (manifest order), before sharding
    std::string skipReason;    // Skipped: why ("needs ../shared: … is absent"); "" otherwise
    std::string exr;           // Mismatch: the render's EXR as written (the report's "exr", its file name), or ""
};

// The work of goldenCheck / goldenUpdate, scene by scene, for tests and callers that want details.
std::vector<GoldenSceneResult> goldenCheckScenes(const GoldenOptions& options);
std::vector<GoldenSceneResult> goldenUpdateScenes(const GoldenOptions& options);

// `ohref golden check`: 0 when every scene rendered matches, 1 when any differs or when no scene
// was rendered (all skipped), unless this is one shard of several (then `golden merge` judges).
// Throws InputError for a missing, malformed or empty manifest or job, or an unknown scene name.
int goldenCheck(const GoldenOptions& options);
// `ohref golden update`: rewrites the manifest (and refs/) and prints what changed; returns 0.
int goldenUpdate(const GoldenOptions& options);

// The JSON report of one check (docs/golden.md "The JSON report"); results of check only
// (Match, Mismatch, Skipped).
struct GoldenReport {
    std::string manifest;           // the manifest's path, as the check read it
    std::string manifestSha256;     // of the manifest's bytes: reports of different manifests do not merge
    Shard shard;                    // which share of the selection this report holds
    std::size_t selectedCount = 0;  // scenes selected before sharding (all shards together)
    std::vector<GoldenSceneResult> scenes;  // this shard's scenes, in manifest order
};

// Deterministic: keys in a fixed order, 2-space indent, trailing newline.
std::string goldenReportToJson(const GoldenReport& report);
// Throws InputError naming the file and the place; checks that the scenes are exactly the
// shard's positions of the selection.
GoldenReport parseGoldenReport(const std::string& jsonText, const std::string& path);
// One report (shard 0/1) from the reports of shards 0..N-1 of one check, scenes back in manifest
// order. `paths[i]` names `reports[i]` in errors. Throws InputError when the reports disagree on
// the manifest, the count or the selection, when an index is missing or repeated, or a scene
// appears twice.
GoldenReport mergeGoldenReports(const std::vector<GoldenReport>& reports, const std::vector<std::string>& paths);

// "golden: 8 match, 0 differ, 6 skipped (needs ../shared: … is absent)": check prints it with its
// time, merge as it is; the distinct reasons of the skips follow the count.
std::string goldenSummary(const std::vector<GoldenSceneResult>& results);

// `ohref golden merge FILES...`: prints the merged scenes' lines in manifest order and the
// summary; 0 when no scene differs (skips allowed, as in check), 1 when any does or when the
// shards together rendered no scene. Throws
// InputError for an unreadable or malformed report or an incomplete or inconsistent set.
int goldenMerge(const std::vector<std::string>& reportFiles, std::function<void(const std::string&)> print = {});
// The same with options.print, and the web page report of all the shards when options.htmlDir is
// set (references from options.goldenDir's refs/, each shard's EXRs from its report's folder).
int goldenMerge(const std::vector<std::string>& reportFiles, const GoldenOptions& options);

}  // namespace ohref::ref
