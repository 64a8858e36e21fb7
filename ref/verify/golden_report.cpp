// ref/verify/golden_report.cpp: the golden check's JSON report (goldenReportToJson,
// parseGoldenReport) and the merge of shards' reports (mergeGoldenReports); docs/golden.md "The
// JSON report", docs/batches.md.
#include "ref/verify/golden.h"

#include "ref/io/error.h"
#include "ref/io/json_reader.h"

#include <algorithm>
#include <filesystem>
#include <map>
#include <optional>

namespace ohref::ref {

namespace {

using Json = JsonReader::Json;
namespace fs = std::filesystem;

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

}  // namespace ohref::ref
