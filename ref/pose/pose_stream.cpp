#include "ref/pose/pose_stream.h"

#include "ref/io/input_file.h"
#include "ref/io/error.h"
#include "ref/io/json_reader.h"
#include "ref/pose/pose_file.h"

#include <algorithm>
#include <cstdio>
#include <stdexcept>
#include <string_view>

namespace ohref::ref {

std::string formatSeconds(double seconds) {
    char text[32];
    std::snprintf(text, sizeof text, "%g", seconds);
    return text;
}

namespace {

using Json = JsonReader::Json;

std::string characterLabel(const StreamCharacter& c) {
    return c.name.empty() ? "character " + std::to_string(c.index)
                          : "character " + std::to_string(c.index) + " (\"" + c.name + "\")";
}

// The keys a keyed line may use, for messages: "\"0\" or \"alice\"".
std::string expectedKeys(const std::vector<StreamCharacter>& characters) {
    std::string out;
    for (std::size_t i = 0; i < characters.size(); ++i) {
        if (i) out += "; ";
        out += "\"" + std::to_string(characters[i].index) + "\"";
        if (!characters[i].name.empty()) out += " or \"" + characters[i].name + "\"";
    }
    return out;
}

// One line, 1-based `line`, into an entry.
PoseStreamEntry parseLine(std::string_view text, const std::string& path, int line, const std::vector<StreamCharacter>& characters) {
    const JsonReader r(path + ":" + std::to_string(line), text);
    const Json& root = r.root();
    PoseStreamEntry entry;
    entry.line = line;
    if (!root.is_object() || !jsonFind(root, "characters")) {
        // A plain PoseFrame: the job's first character's.
        r.topObject({"timestamp", "morphWeights", "targetWeights", "joints", "nodeWorld"});
        entry.timestamp = r.number(r.required(root, "", "timestamp", "the PoseFrame's time in seconds"), "/timestamp");
        if (characters.size() != 1 || characters.front().index != 0)
            r.fail("", "a line without \"characters\" poses the job's one character; this job has " +
                           std::to_string(characters.size()) + ": key the line by character ({\"timestamp\": t, \"characters\": {...}})");
        entry.poses.push_back(parsePoseObject(r, root, "", *characters.front().scene));
        entry.poses.back().timestamp = entry.timestamp;
        return entry;
    }
    r.topObject({"timestamp", "characters"});
    entry.timestamp = r.number(r.required(root, "", "timestamp", "the line's time in seconds"), "/timestamp");
    const Json& keyed = r.object(*jsonFind(root, "characters"), "/characters");
    std::vector<const Json*> given(characters.size(), nullptr);
    std::vector<std::string> givenAt(characters.size());
    for (const auto& [key, value] : keyed.items()) {
        const std::string at = jsonChild("/characters", key);
        std::size_t c = 0;
        while (c < characters.size() && key != std::to_string(characters[c].index) &&
               (characters[c].name.empty() || key != characters[c].name))
            ++c;
        if (c == characters.size()) r.fail(at, "names no character of the job (expected " + expectedKeys(characters) + ")");
        if (given[c]) r.fail(at, characterLabel(characters[c]) + " is also given as " + givenAt[c]);
        given[c] = &value;
        givenAt[c] = at;
    }
    for (std::size_t c = 0; c < characters.size(); ++c) {
        if (!given[c]) r.fail("/characters", "missing the pose of " + characterLabel(characters[c]) + " (key " +
                                                 expectedKeys({characters[c]}) + "): every line poses every character");
        PoseFrame pose = parsePoseObject(r, *given[c], givenAt[c], *characters[c].scene);
        if (jsonFind(*given[c], "timestamp") && pose.timestamp != entry.timestamp)
            r.fail(givenAt[c] + "/timestamp", "is " + formatSeconds(pose.timestamp) + ", not the line's " +
                                                  formatSeconds(entry.timestamp) + " (leave it out or give the same)");
        pose.timestamp = entry.timestamp;
        entry.poses.push_back(std::move(pose));
    }
    return entry;
}

bool blank(std::string_view s) { return s.find_first_not_of(" \t") == std::string_view::npos; }

}  // namespace

PoseStream parsePoseStream(const std::string& text, const std::string& path, const std::vector<StreamCharacter>& characters) {
    if (characters.empty()) throw InputError(path + ": a pose stream needs a character to pose");
    PoseStream stream;
    stream.path = path;
    std::size_t start = 0;
    int line = 0;
    while (start < text.size()) {
        ++line;
        std::size_t end = text.find('\n', start);
        if (end == std::string::npos) end = text.size();
        std::string_view s(text.data() + start, end - start);
        if (!s.empty() && s.back() == '\r') s.remove_suffix(1);
        start = end + 1;
        if (blank(s))
            throw InputError(path + ":" + std::to_string(line) + ": empty line (JSON Lines: one PoseFrame object a line)");
        PoseStreamEntry entry = parseLine(s, path, line, characters);
        if (!stream.entries.empty() && !(entry.timestamp > stream.entries.back().timestamp)) {
            const PoseStreamEntry& kept = stream.entries.back();
            stream.dropped.push_back({line, entry.timestamp, kept.line, kept.timestamp});
            continue;
        }
        stream.entries.push_back(std::move(entry));
    }
    if (stream.entries.empty()) throw InputError(path + ": no PoseFrame lines (JSON Lines: one PoseFrame object a line)");
    return stream;
}

PoseStream loadPoseStream(const std::string& path, const std::vector<StreamCharacter>& characters) {
    return parsePoseStream(readInputFile(path, kMaxInputFileBytes, "a pose stream"), path, characters);
}

std::shared_ptr<const PoseFrame> streamPose(const std::shared_ptr<const PoseStream>& stream, std::size_t entry,
                                            std::size_t character) {
    return std::shared_ptr<const PoseFrame>(stream, &stream->entries.at(entry).poses.at(character));
}

PoseStream loadPoseStream(const std::string& path, const Scene& scene) { return loadPoseStream(path, {{0, "", &scene}}); }

std::vector<StreamCharacter> streamCharacters(const Job& job, std::span<const Scene> scenes) {
    const std::vector<CharacterDesc> characters = jobCharacters(job);
    if (scenes.size() != characters.size())
        throw std::logic_error("streamCharacters: one scene per character of the job");
    std::vector<StreamCharacter> out;
    for (std::size_t k = 0; k < characters.size(); ++k) out.push_back({static_cast<int>(k), characters[k].name, &scenes[k]});
    return out;
}

void giveStreamPoses(Job& job, const std::shared_ptr<const PoseStream>& stream, std::size_t entry) {
    if (job.characters.empty()) {
        job.pose.given = streamPose(stream, entry, 0);
        return;
    }
    for (std::size_t k = 0; k < job.characters.size(); ++k) job.characters[k].pose.given = streamPose(stream, entry, k);
}

std::vector<std::string> PoseStream::checkOrder(bool holdLast) const {
    std::vector<std::string> warnings;
    for (const DroppedPoseLine& d : dropped) {
        const std::string what = path + ":" + std::to_string(d.line) + ": timestamp " + formatSeconds(d.timestamp) +
                                 " is not after line " + std::to_string(d.previousLine) + "'s " +
                                 formatSeconds(d.previousTimestamp);
        if (!holdLast) throw InputError(what + " (lines must be in increasing time; --poses-hold-last skips such lines)");
        warnings.push_back(what + ": line skipped, the pose of line " + std::to_string(d.previousLine) + " kept");
    }
    return warnings;
}

PoseSelection PoseStream::select(double time, double previousTime, bool holdLast, const std::string& what) const {
    // The first entry after `time`; the one before it is the latest not after.
    const auto after = std::upper_bound(entries.begin(), entries.end(), time,
                                        [](double t, const PoseStreamEntry& e) { return t < e.timestamp; });
    if (after == entries.begin())
        throw InputError(path + ": " + what + ": no PoseFrame at or before it (the first, line " +
                         std::to_string(entries.front().line) + ", is at t = " + formatSeconds(entries.front().timestamp) +
                         " s; there is no earlier pose to hold)");
    PoseSelection s;
    s.entry = static_cast<std::size_t>(after - entries.begin()) - 1;
    const PoseStreamEntry& e = entries[s.entry];
    if (e.timestamp <= previousTime) {
        const std::string gap = what + ": no PoseFrame arrived since the previous frame (t = " + formatSeconds(previousTime) +
                                " s); the last, line " + std::to_string(e.line) + ", is at t = " + formatSeconds(e.timestamp) + " s";
        if (!holdLast) throw InputError(path + ": " + gap + " (--poses-hold-last holds it)");
        s.held = true;
        s.warning = path + ":" + std::to_string(e.line) + ": " + gap + ": holding it";
    }
    return s;
}

PoseSelection PoseStream::selectFrame(int frame, int step, double fps, bool holdLast) const {
    const double t = static_cast<double>(frame) / fps;
    const double previous = (static_cast<double>(frame) - static_cast<double>(step)) / fps;
    return select(t, previous, holdLast, "frame " + std::to_string(frame) + " (t = " + formatSeconds(t) + " s)");
}

}  // namespace ohref::ref
