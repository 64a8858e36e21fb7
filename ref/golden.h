// ref/golden.h: the golden set (golden/, docs/golden.md): reference scenes kept bit-exact.
//
// golden/manifest.json lists scenes; each names a job file (relative to the golden folder) and
// holds, per layer of the frame (frameAovNames: every buffer, the shadow map and bloom levels
// included), the SHA-256 (ref/sha256.h) of the layer's pixel bytes exactly as the Frame holds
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
#pragma once

#include "ref/frame.h"

#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace ohref::ref {

struct GoldenOptions {
    std::string goldenDir = "golden";
    std::vector<std::string> scenes;  // empty: all; an unknown name is an InputError
    std::string reportDir;            // where a mismatching scene's EXR and report go; empty: none written
    std::string sharedDir;            // the ../shared folder; empty: <goldenDir>/../../shared
    std::function<void(const std::string&)> print;  // one message per call (a mismatch adds a second line); empty: stdout
};

// One manifest entry.
struct GoldenScene {
    std::string name;
    std::string job;  // relative to the golden folder
    bool needsShared = false;
    std::vector<std::pair<std::string, std::string>> layers;  // (layer, sha256 hex), in frame order
};

struct GoldenManifest {
    std::vector<GoldenScene> scenes;
};

// Throws InputError naming the file and the place on any problem.
GoldenManifest parseGoldenManifest(const std::string& jsonText, const std::string& path);
// Deterministic: keys in a fixed order, 2-space indent, trailing newline.
std::string goldenManifestToJson(const GoldenManifest& manifest);

// The pass of kPasses that writes `layer` ("hdr_color" → "forward", "bloom_up_2" → "bloom"),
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
    std::string message;  // the line printed for the scene
};

// The work of goldenCheck / goldenUpdate, scene by scene, for tests and callers that want details.
std::vector<GoldenSceneResult> goldenCheckScenes(const GoldenOptions& options);
std::vector<GoldenSceneResult> goldenUpdateScenes(const GoldenOptions& options);

// `ohref golden check`: 0 when every scene rendered matches, 1 when any differs. Throws InputError
// for a missing or malformed manifest or job, or an unknown scene name.
int goldenCheck(const GoldenOptions& options);
// `ohref golden update`: rewrites the manifest (and refs/) and prints what changed; returns 0.
int goldenUpdate(const GoldenOptions& options);

}  // namespace ohref::ref
