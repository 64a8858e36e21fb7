// ref/verify/html_report.h: the diff report as a static web page (docs/diff.md "The web page
// report", docs/golden.md), written by `ohref diff --html DIR`, `ohref golden check --html DIR`
// and `ohref golden merge --html DIR`.
//
// The folder holds index.html, report.css and report.js (the page, the same bytes for every
// report: ref/verify/report_page/), report-data.js (the report itself, `window.ohrefReport = {…}`),
// the images as PNG (img/sN/LAYER-reference.png, -test.png, -heatmap.png) and, for the layers the
// large view reads pixel values of, data/sN-LAYER.js (`ohrefReportData[...] = {…}` with base64
// binary16, float32, uint32 or unorm8 arrays). Everything is loaded with <script> and <img>, so
// the page opens from file:// with no server and no network (fetch() of a local file is blocked
// there).
//
// Per scene: its status line (a match or a skip is one line), then, for a scene that differs,
// the first divergent pass, then every pass in kPasses order with each of its layers: the
// reference, the test and the heatmap (display images through the pipeline's tonemap at
// exposure 1; depth, masks and IDs false-coloured, reference and test on one scale), the diff's
// statistics and ꟻLIP, and the tolerance that decided. Pixel values are kept for the first
// changed layer of a scene and for `final` (a whole frame's worth of float arrays per layer would
// make a report of every scene hundreds of MB).
//
// The folder is written as "<DIR>.tmp-<pid>" and renamed to DIR when complete, so a failure
// leaves no half report; an existing DIR is replaced only when it is an earlier report
// (it holds report-data.js), never another folder. Not here: rendering, the golden verdict.
#pragma once

#include "ref/verify/diff.h"

#include <string>
#include <vector>

namespace ohref::ref {

// One scene (or, for `ohref diff`, the one pair of files) of the report.
struct HtmlScene {
    std::string name;
    std::string status;   // "match", "mismatch", "skipped" (golden) or "pass", "fail" (diff)
    std::string message;  // the line the command printed for it
    // The files compared; reference "" when there is none (a scene whose reference is not
    // committed: only the test is shown). Both "" for a scene shown as one line.
    std::string test, reference;
    // Golden: the layers whose hashes changed, which decide (the diff then only measures);
    // empty with `hashVerdict` false: each layer's diff verdict decides.
    bool hashVerdict = false;
    std::vector<std::string> changedLayers;
    DiffOptions diff;  // the comparison's tolerances (its test and reference are the fields above)
    const DiffReport* report = nullptr;  // a diff of test and reference already made, or null
    std::string links;  // a file of the report folder to link from the scene (its EXR), or ""
};

struct HtmlReport {
    std::string title;    // "ohref golden check", "ohref diff"
    std::string summary;  // the verdict line
    std::vector<HtmlScene> scenes;
};

// The report folder being written: "<dir>.tmp-<pid>" until commit() renames it to `dir`; removed
// when destroyed uncommitted. Throws InputError when `dir` exists and is not a folder, or is a
// folder that holds no earlier report (a report never replaces other files).
class HtmlReportFolder {
  public:
    explicit HtmlReportFolder(std::string dir);
    ~HtmlReportFolder();
    HtmlReportFolder(const HtmlReportFolder&) = delete;
    HtmlReportFolder& operator=(const HtmlReportFolder&) = delete;
    const std::string& staging() const { return staging_; }
    const std::string& dir() const { return dir_; }
    void commit();

  private:
    std::string dir_, staging_;
    bool committed_ = false;
};

// Before any work: whether `dir` can become a report (what HtmlReportFolder checks, and that its
// parent folder can be written). Throws InputError naming the option and the problem.
void checkHtmlReportDir(const std::string& option, const std::string& dir);

// Writes the page, its data and its images into folder.staging() (then call commit()). Throws
// InputError for an unreadable image file.
void writeHtmlReport(const HtmlReport& report, const HtmlReportFolder& folder);

// `ohref diff --html DIR`: the page of one diff (options.htmlDir), written whole or not at all.
void writeDiffHtml(const DiffOptions& options, const DiffReport& report);

// The page's static files (ref/verify/report_page/, embedded at build time by CMake).
extern const char* const kReportPageHtml;
extern const char* const kReportPageCss;
extern const char* const kReportPageJs;

}  // namespace ohref::ref
