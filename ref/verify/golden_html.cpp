#include "ref/verify/golden_html.h"

#include "ref/verify/html_report.h"

#include <filesystem>
#include <system_error>

namespace ohref::ref {

namespace {

namespace fs = std::filesystem;

const char* statusName(GoldenStatus status) {
    return status == GoldenStatus::Mismatch ? "mismatch" : status == GoldenStatus::Skipped ? "skipped" : "match";
}

// The page's scenes; `staging`: the folder being written, whose files are linked by name.
HtmlReport goldenPage(const GoldenOptions& o, const std::vector<GoldenSceneResult>& results, const std::string& title,
                      const std::string& staging) {
    HtmlReport page{title, goldenSummary(results), {}};
    for (const GoldenSceneResult& r : results) {
        HtmlScene scene;
        scene.name = r.name;
        scene.status = statusName(r.status);
        scene.message = r.message;
        if (r.status == GoldenStatus::Mismatch && !r.exr.empty()) {
            scene.test = r.exr;
            const fs::path ref = fs::path(o.goldenDir) / "refs" / (r.name + ".exr");
            std::error_code ec;
            if (fs::is_regular_file(ref, ec)) scene.reference = ref.string();
            scene.hashVerdict = true;
            scene.changedLayers = r.divergence.changedLayers;
            scene.diff.allowMissing = true;  // the committed reference leaves the shadow map and bloom levels out
            const fs::path exr(r.exr);
            std::error_code rel;
            scene.links = exr.parent_path() == fs::path(staging) ? exr.filename().string()
                                                                 : fs::relative(fs::absolute(exr), fs::absolute(o.htmlDir), rel).string();
        }
        page.scenes.push_back(std::move(scene));
    }
    return page;
}

}  // namespace

std::vector<GoldenSceneResult> goldenCheckScenesWithHtml(const GoldenOptions& options) {
    HtmlReportFolder folder(options.htmlDir);
    GoldenOptions run = options;
    if (run.reportDir.empty()) run.exrFolder = folder.staging();
    const std::vector<GoldenSceneResult> results = goldenCheckScenes(run);
    writeHtmlReport(goldenPage(options, results, "ohref golden check", folder.staging()), folder);
    folder.commit();
    return results;
}

void writeGoldenHtml(const GoldenOptions& options, const std::vector<GoldenSceneResult>& results, const std::string& title) {
    HtmlReportFolder folder(options.htmlDir);
    writeHtmlReport(goldenPage(options, results, title, folder.staging()), folder);
    folder.commit();
}

}  // namespace ohref::ref
