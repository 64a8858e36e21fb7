#include "ref/verify/html_report.h"

#include "ref/frame/pass_table.h"
#include "ref/io/atomic_file.h"
#include "ref/io/error.h"
#include "ref/io/output.h"
#include "ref/verify/golden.h"
#include "ref/verify/report_images.h"

#include <nlohmann/json.hpp>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>
#include <system_error>

namespace ohref::ref {

namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

// The file every report holds and no other folder is likely to: what marks an earlier report.
constexpr const char* kDataFile = "report-data.js";

Json number(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

// A layer or scene name as a file name: letters, digits, '_', '-', '.'; anything else '_'.
std::string fileSafe(const std::string& name) {
    std::string out = name.empty() ? std::string("_") : name;
    for (char& c : out)
        if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.')) c = '_';
    if (out[0] == '.') out[0] = '_';
    return out;
}

// `dir` without trailing separators ("out/html/" is "out/html"), so "<dir>.tmp-<pid>" is its sibling.
std::string folderPath(const std::string& dir) {
    std::string out = dir;
    while (out.size() > 1 && out.back() == '/') out.pop_back();
    return out;
}

// "" when `dir` may become a report: absent, or an earlier report; else why not.
std::string notReplaceable(const std::string& dir) {
    std::error_code ec;
    const fs::file_status st = fs::symlink_status(dir, ec);
    if (!fs::exists(st)) return {};
    if (!fs::is_directory(st)) return "exists and is not a folder";
    if (fs::is_empty(dir, ec) || fs::is_regular_file(fs::path(dir) / kDataFile, ec)) return {};
    return std::string("is a folder that holds no earlier report (no ") + kDataFile + "): a report replaces only an earlier report";
}

// kPasses' index of the pass that writes `layer`; after every pass for a name that is no buffer.
int passOrder(const std::string& pass) {
    const std::optional<GroupId> group = findGroupId(pass);
    return group ? toIndex(*group) : kGroupCount;
}

std::string passOf(const std::string& layer) {
    const std::string pass(goldenLayerPass(layer));
    return pass.empty() ? std::string("other") : pass;
}

// A layer of the file by name; a plain image's one layer answers to any name (as in the diff).
const ImageLayer* findLayer(const ImageFile* file, const std::string& name) {
    if (!file || file->layers.empty()) return nullptr;
    if (!file->isExr) return &file->layers.front();
    for (const ImageLayer& l : file->layers)
        if (l.name == name) return &l;
    return nullptr;
}

const LayerReport* findReport(const DiffReport* diff, const std::string& name) {
    if (!diff) return nullptr;
    for (const LayerReport& l : diff->layers)
        if (l.layer == name) return &l;
    return nullptr;
}

// The layers shown, in the test's order: with a diff, the compared, the test-only and the
// missing layers it names; without, every layer of the test.
std::vector<std::string> shownLayers(const ImageFile& test, const DiffReport* diff) {
    std::vector<std::string> names;
    if (!diff) {
        for (const ImageLayer& l : test.layers) names.push_back(l.name);
    } else {
        for (const LayerReport& l : diff->layers) names.push_back(l.layer);
        names.insert(names.end(), diff->testOnlyLayers.begin(), diff->testOnlyLayers.end());
        names.insert(names.end(), diff->missingLayers.begin(), diff->missingLayers.end());
    }
    // kPasses order, then the frame's buffer order within a pass (an EXR's layers are in name order).
    const auto order = [](const std::string& name) {
        const std::optional<BufferId> id = findBufferId(name);
        return std::pair{passOrder(passOf(name)), id ? toIndex(*id) : kBufferCount};
    };
    std::stable_sort(names.begin(), names.end(), [&](const std::string& a, const std::string& b) { return order(a) < order(b); });
    return names;
}

Json toleranceJson(const HtmlScene& scene, const LayerReport* report) {
    if (scene.hashVerdict) return {{"rule", "hash"}};
    if (!report) return {{"rule", "presence"}};
    const LayerTolerance& t = report->tolerance;
    return {{"rule", "tolerance"}, {"fail", std::isnan(t.fail) ? 0.0 : t.fail}, {"ulp", t.ulp}, {"shift", t.shift},
            {"allowedFailShare", t.allowedFailShare}, {"raw", t.raw}, {"warn", number(t.warn)}};
}

Json statsJson(const LayerReport& l) {
    double maxAbs = 0, rmse = 0, psnr = std::numeric_limits<double>::infinity();
    for (const ChannelMetrics& c : l.channels) {
        maxAbs = std::max(maxAbs, c.maxAbs);
        rmse = std::max(rmse, c.rmse);
        psnr = std::min(psnr, c.psnr);
    }
    return {{"maxAbs", maxAbs}, {"rmse", rmse}, {"psnr", number(psnr)}, {"failShare", l.failShare},
            {"warnShare", number(l.warnShare)}, {"flipMean", number(l.flipMean)}, {"worst", {l.worstX, l.worstY}},
            {"sizeMismatch", l.sizeMismatch}, {"summary", l.summary}};
}

// Writes one scene's images and data into the staging folder and returns what the page reads of it.
class SceneWriter {
  public:
    SceneWriter(const HtmlScene& scene, std::size_t index, const fs::path& staging)
        : scene_(scene), id_("s" + std::to_string(index)), staging_(staging) {}

    Json write() {
        Json j = {{"id", id_}, {"name", scene_.name}, {"status", scene_.status}, {"message", scene_.message},
                  {"link", scene_.links}, {"test", scene_.test}, {"reference", scene_.reference}, {"passes", Json::array()}};
        if (scene_.test.empty()) return j;
        const ImageFile test = loadImageFile(scene_.test);
        std::optional<ImageFile> ref;
        if (!scene_.reference.empty()) ref = loadImageFile(scene_.reference);
        DiffReport own;
        const DiffReport* diff = scene_.report;
        if (!diff && ref) {
            DiffOptions o = scene_.diff;
            o.test = scene_.test;
            o.reference = scene_.reference;
            o.heatmapPng.clear(), o.jsonOut.clear(), o.htmlDir.clear();
            own = diffImages(o);
            diff = &own;
        }
        const std::vector<std::string> names = shownLayers(test, diff);
        std::vector<Json> layers;
        std::string firstChanged;
        for (const std::string& name : names) {
            layers.push_back(layerJson(name, findLayer(&test, name), findLayer(ref ? &*ref : nullptr, name), findReport(diff, name)));
            if (firstChanged.empty() && layers.back()["changed"].get<bool>()) firstChanged = name;
        }
        // Pixel values: the first changed layer (or the first layer) and final.
        const std::string chosen = firstChanged.empty() && !names.empty() ? names.front() : firstChanged;
        for (std::size_t i = 0; i < names.size(); ++i)
            if (names[i] == chosen || names[i] == bufferName(BufferId::Final))
                layers[i]["data"] = writeValues(names[i], findLayer(&test, names[i]), findLayer(ref ? &*ref : nullptr, names[i]));
        for (std::size_t i = 0; i < names.size(); ++i) {
            const std::string pass = passOf(names[i]);
            if (j["passes"].empty() || j["passes"].back()["name"] != pass)
                j["passes"].push_back({{"name", pass}, {"changed", false}, {"layers", Json::array()}});
            Json& p = j["passes"].back();
            p["changed"] = p["changed"].get<bool>() || layers[i]["changed"].get<bool>();
            p["layers"].push_back(layers[i]);
        }
        j["firstPass"] = firstChanged.empty() ? std::string() : passOf(firstChanged);
        j["firstLayer"] = firstChanged;
        if (diff) j["verdict"] = diff->summary;
        return j;
    }

  private:
    std::string image(const std::string& layer, const char* role, const raster::Image<raster::Rgba8>& pixels) {
        const std::string rel = "img/" + id_ + "/" + fileSafe(layer) + "-" + role + ".png";
        fs::create_directories(staging_ / "img" / id_);
        writePng((staging_ / rel).string(), pixels);
        return rel;
    }

    Json layerJson(const std::string& name, const ImageLayer* t, const ImageLayer* r, const LayerReport* report) {
        const ImageLayer& any = t ? *t : *r;
        const LayerKind kind = layerKind(any);
        const DisplayRange range = kind == LayerKind::Depth ? displayRange(any, t && r ? r : nullptr) : DisplayRange{};
        const bool inChanged = std::find(scene_.changedLayers.begin(), scene_.changedLayers.end(), name) != scene_.changedLayers.end();
        const bool changed = scene_.hashVerdict ? inChanged : report ? !report->pass : (r && !t);
        std::string verdict = scene_.hashVerdict ? (inChanged ? "changed" : "unchanged")
                              : report          ? (report->pass ? "pass" : "fail")
                              : t               ? "only in the test"
                                                : "missing from the test";
        Json j = {{"name", name}, {"kind", layerKindName(kind)}, {"changed", changed}, {"verdict", verdict},
                  {"width", any.width}, {"height", any.height}, {"channels", any.channels},
                  {"tolerance", toleranceJson(scene_, report)}, {"data", nullptr}};
        if (kind == LayerKind::Depth) j["range"] = {range.low, range.high};
        Json images = Json::object();
        if (r) images["reference"] = image(name, "reference", displayImage(*r, kind, range));
        if (t) images["test"] = image(name, "test", displayImage(*t, kind, range));
        if (report) {
            j["stats"] = statsJson(*report);
            if (!report->errorMap.empty() && !report->sizeMismatch) {
                double scale = 1;
                images["heatmap"] = image(name, "heatmap", heatmapImage(*report, false, &scale));
                j["heatmap"] = {{"metric", std::isnan(report->flipMean) ? "max abs error" : "FLIP"}, {"scale", scale}};
            }
        }
        j["images"] = images;
        return j;
    }

    std::string writeValues(const std::string& layer, const ImageLayer* t, const ImageLayer* r) {
        const std::string key = id_ + "/" + layer;
        Json j = {{"key", key}};
        for (const auto& [role, l] : {std::pair{"test", t}, std::pair{"reference", r}}) {
            if (!l) continue;
            const LayerValues v = layerValues(*l, layerKind(*l));
            j[role] = {{"width", l->width}, {"height", l->height}, {"channels", l->channels}, {"type", v.type}, {"base64", v.base64}};
        }
        const std::string rel = "data/" + id_ + "-" + fileSafe(layer) + ".js";
        fs::create_directories(staging_ / "data");
        writeFileAtomic((staging_ / rel).string(), "ohrefReportData[" + Json(key).dump() + "] = " + j.dump() + ";\n");
        return rel;
    }

    const HtmlScene& scene_;
    std::string id_;
    fs::path staging_;
};

}  // namespace

HtmlReportFolder::HtmlReportFolder(std::string dir) : dir_(folderPath(dir)) {
    if (const std::string why = notReplaceable(dir_); !why.empty()) throw InputError(dir_ + ": " + why);
    staging_ = dir_ + ".tmp-" + std::to_string(::getpid());
    std::error_code ec;
    fs::remove_all(staging_, ec);
    fs::create_directories(staging_, ec);
    if (ec) throw InputError(staging_ + ": cannot create the report folder: " + ec.message());
}

HtmlReportFolder::~HtmlReportFolder() {
    if (committed_) return;
    std::error_code ec;
    fs::remove_all(staging_, ec);
}

void HtmlReportFolder::commit() {
    // An earlier report moves aside first, so DIR is the old report or the new one at every moment.
    std::error_code ec;
    const std::string old = dir_ + ".old-" + std::to_string(::getpid());
    const bool replacing = fs::exists(fs::symlink_status(dir_, ec));
    if (replacing) {
        fs::remove_all(old, ec);
        fs::rename(dir_, old, ec);
        if (ec) throw InputError(dir_ + ": cannot replace the earlier report: " + ec.message());
    }
    fs::rename(staging_, dir_, ec);
    if (ec) throw InputError(dir_ + ": cannot write the report: " + ec.message());
    committed_ = true;
    if (replacing) fs::remove_all(old, ec);
}

void checkHtmlReportDir(const std::string& option, const std::string& dir) {
    if (const std::string why = notReplaceable(dir); !why.empty()) throw InputError(option + " " + dir + ": " + why);
    const fs::path parent = fs::path(folderPath(dir)).parent_path();
    try {
        probeOutputFolder(parent.empty() ? std::string(".") : parent.string());
    } catch (const InputError& e) {
        throw InputError(option + " " + dir + ": " + e.what());
    }
}

void writeHtmlReport(const HtmlReport& report, const HtmlReportFolder& folder) {
    const fs::path staging(folder.staging());
    Json scenes = Json::array();
    for (std::size_t i = 0; i < report.scenes.size(); ++i) scenes.push_back(SceneWriter(report.scenes[i], i, staging).write());
    const Json root = {{"title", report.title}, {"summary", report.summary}, {"scenes", scenes}};
    writeFileAtomic((staging / kDataFile).string(), "window.ohrefReport = " + root.dump(1) + ";\n");
    writeFileAtomic((staging / "index.html").string(), kReportPageHtml);
    writeFileAtomic((staging / "report.css").string(), kReportPageCss);
    writeFileAtomic((staging / "report.js").string(), kReportPageJs);
}

void writeDiffHtml(const DiffOptions& options, const DiffReport& report) {
    HtmlReportFolder folder(options.htmlDir);
    HtmlScene scene;
    scene.name = fs::path(options.test).filename().string();
    scene.status = report.pass ? "pass" : "fail";
    scene.message = report.summary;
    scene.test = options.test;
    scene.reference = options.reference;
    scene.diff = options;
    scene.report = &report;
    writeHtmlReport(HtmlReport{"ohref diff", report.summary, {scene}}, folder);
    folder.commit();
}

}  // namespace ohref::ref
