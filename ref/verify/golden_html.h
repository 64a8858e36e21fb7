// ref/verify/golden_html.h: the web page report (ref/verify/html_report.h) of a golden check or
// of the merge of a sharded check's reports (docs/golden.md "The web page report").
//
// Per scene of the check, in manifest order: a match or a skip is one line; a mismatch shows the
// render's EXR (the report folder's, or, without --report, the copy kept in the page's folder)
// against the committed reference golden/refs/NAME.exr, layer by layer. The manifest's hashes
// decide which layers changed (bit for bit); the diff (exact, ꟻLIP) only measures how. Layers the
// committed reference leaves out (the shadow map, the bloom levels) and scenes that need
// ../shared (no committed EXR) show the test alone.
#pragma once

#include "ref/verify/golden.h"

#include <string>
#include <vector>

namespace ohref::ref {

// goldenCheckScenes, with the page written to options.htmlDir once every scene has rendered
// (the render of a mismatching scene kept in it when options.reportDir is "").
std::vector<GoldenSceneResult> goldenCheckScenesWithHtml(const GoldenOptions& options);

// The page of `results` (check or merge results; a mismatch's `exr` is its render) into
// options.htmlDir, written whole or not at all; references from options.goldenDir.
void writeGoldenHtml(const GoldenOptions& options, const std::vector<GoldenSceneResult>& results, const std::string& title);

}  // namespace ohref::ref
