// ref/pose/pose_stream.h: pose streams, PoseFrames with timestamps as a streaming client sends
// them, replayed the way the engine's jitter buffer hands them to its CPU phase (docs/job.md
// "Pose streams", `ohref render --frames A:B --poses FILE`, `ohref pose --poses FILE --frame N`).
//
// A stream is a JSON Lines file: one JSON object a line, in increasing time. A line is either
//   a plain PoseFrame (ref/pose/pose_file.h) whose "timestamp" is required: the pose of the job's
//   one character (character 0; an error in a job of several), or
//   {"timestamp": t, "characters": {"<name or index>": PoseFrame, ...}}: a pose for every
//   character of the job, keyed by the character's name or its index ("0"); a PoseFrame in it
//   may leave out "timestamp" or must give the line's.
// The selection rule: frame f of a sequence (t = f / fps, as --frames defines) uses the entry whose
// timestamp is the latest not after t (timestamps and t compared as doubles). Missing poses:
//   before the first: no entry has a timestamp <= t;
//   a gap: no entry arrived in (t_prev, t], t_prev = (f - STEP) / fps being the previous frame of
//     the sequence (the frame STEP before, whether or not this run renders it, so every shard and
//     --resume sees the same rule), i.e. frame f would show the pose frame f - STEP showed.
// A line out of order (timestamp not greater than the previous kept line's) is dropped.
// Missing poses and dropped lines are errors (InputError, exit 2) naming the file and line
// unless hold-last is asked for: then a gap holds the last good pose and a dropped line is
// skipped, each a warning naming the line; before the first is an error either way (there is no
// pose to hold). Malformed lines: InputError "<file>:<line>: <JSON pointer>: <problem>".
#pragma once

#include "ref/pose/pose.h"
#include "ref/scene/job.h"
#include "ref/scene/scene.h"

#include <cstddef>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace ohref::ref {

// A character a stream poses: its index in the job, its name (the job's `characters[k].name`, ""
// for none) and its loaded scene (the PoseFrames are checked against it).
struct StreamCharacter {
    int index = 0;
    std::string name;
    const Scene* scene = nullptr;
};

// One line of the stream.
struct PoseStreamEntry {
    double timestamp = 0.0;
    int line = 0;                  // 1-based line of the file
    std::vector<PoseFrame> poses;  // one per StreamCharacter given to parsePoseStream, in that order
};

// A line dropped for its time: not after the line kept before it.
struct DroppedPoseLine {
    int line = 0;
    double timestamp = 0.0;
    int previousLine = 0;
    double previousTimestamp = 0.0;
};

// The entry a frame uses, and what was missing about it.
struct PoseSelection {
    std::size_t entry = 0;  // into PoseStream::entries
    bool held = false;      // a gap: the entry is the last good pose, held
    std::string warning;    // held: the warning to print ("" otherwise)
};

struct PoseStream {
    std::string path;
    std::vector<PoseStreamEntry> entries;     // in increasing timestamp
    std::vector<DroppedPoseLine> dropped;     // lines out of order, in file order

    // Throws InputError for the first dropped line unless `holdLast`; returns one warning per
    // dropped line ("poses.jsonl:7: timestamp 0.25 is not after line 6's 0.291667: line skipped").
    std::vector<std::string> checkOrder(bool holdLast) const;

    // The entry of time `time` under the selection rule, `previousTime` being the previous frame's
    // time. `what` names the frame in messages ("frame 7 (t = 0.291667 s)"). Throws InputError
    // "<file>: <what>: ..." before the first entry, and for a gap unless `holdLast`.
    PoseSelection select(double time, double previousTime, bool holdLast, const std::string& what) const;

    // select() for frame `frame` of a sequence at `fps` frames a second with step `step`:
    // t = frame / fps, previous t = (frame - step) / fps.
    PoseSelection selectFrame(int frame, int step, double fps, bool holdLast) const;
};

// Parses JSON Lines `text` read from `path` for the job's `characters` (at least one; a plain line
// poses a job's one character, so it needs exactly one, character 0). Throws InputError "<path>:<line>: ..." for a
// malformed line (the JSON pointer of the field when there is one), a line without the pose of
// some character, a key that names no character, and "<path>: no PoseFrame lines" for a stream
// without any. Lines out of order are kept in `dropped`, not thrown (checkOrder judges).
PoseStream parsePoseStream(const std::string& text, const std::string& path, const std::vector<StreamCharacter>& characters);
PoseStream loadPoseStream(const std::string& path, const std::vector<StreamCharacter>& characters);
// The stream of a job with one character (character 0, no name) on `scene`.
PoseStream loadPoseStream(const std::string& path, const Scene& scene);

// Character `character`'s pose (its position in the StreamCharacter list the stream was parsed
// for) in entry `entry`, sharing the stream's ownership: what a job's `pose.given` takes.
std::shared_ptr<const PoseFrame> streamPose(const std::shared_ptr<const PoseStream>& stream, std::size_t entry,
                                            std::size_t character = 0);

// The job's characters as a stream poses them: index, name (`characters[k].name`, "" for none) and
// scene, `scenes` holding one per character in the job's order (loadJobScenes).
std::vector<StreamCharacter> streamCharacters(const Job& job, std::span<const Scene> scenes);
// Gives every character of `job` its pose of entry `entry` (`pose.given`), the stream having been
// parsed for streamCharacters(job, ...).
void giveStreamPoses(Job& job, const std::shared_ptr<const PoseStream>& stream, std::size_t entry);

// "0.291667": a time as messages print it (%g).
std::string formatSeconds(double seconds);

}  // namespace ohref::ref
