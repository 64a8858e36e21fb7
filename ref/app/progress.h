// ref/app/progress.h: the progress line of a long render on a terminal (docs/cli.md).
//
//   ohref: [#########...............]  38 %  frame 2/10  forward (4/21)  12.4 s, about 20 s left
//
// The work is a list of stages (the frame's passes, then writing the files), each with a weight:
// its expected cost, from the cost model of ohref's passes (kPasses' costMsPerMpx in
// ref/frame/pass_table.h: per pixel of the size the pass writes, measured at 1080p on the
// development machine, shared by the passes of a group; only the ratios matter). A background thread
// redraws the line four times a second: done weight plus the running stage's elapsed share (by
// the rate of the stages done so far, capped at 95 % of the stage), elapsed time, and the time
// left at that rate. A sequence adds "frame i/n" and counts whole frames. Nothing is printed,
// and no thread started, when the line is disabled (stderr is not a terminal, or --quiet); the
// line is cleared when the bar is destroyed. Output never depends on it.
#pragma once

#include "ref/frame/frame.h"
#include "ref/scene/job.h"

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace ohref::ref {

struct ProgressStage {
    std::string name;
    double weight = 1.0;
};

// The frame's passes that run (passesToRun indices into `passes`), then "write", with weights.
std::vector<ProgressStage> frameStages(const Job& job, const std::vector<PassDesc>& passes, const std::vector<int>& passesRun);

class ProgressLine {
  public:
    // frames: how many frames the run renders (1 for a still).
    ProgressLine(bool enabled, std::vector<ProgressStage> stages, int frames = 1);
    ~ProgressLine();
    ProgressLine(const ProgressLine&) = delete;
    ProgressLine& operator=(const ProgressLine&) = delete;

    // Stage `stage` of frame `frame` (0-based) starts.
    void begin(int frame, int stage);
    bool enabled() const { return enabled_; }
    std::string line() const;  // what would be drawn now (for tests)

  private:
    void run();
    std::string lineLocked() const;

    bool enabled_;
    std::vector<ProgressStage> stages_;
    int frames_;
    double totalWeight_ = 0.0;
    std::chrono::steady_clock::time_point start_, stageStart_;
    int frame_ = 0, stage_ = -1;
    double doneWeight_ = 0.0;  // of the current frame's stages before stage_
    double doneSeconds_ = 0.0;  // time spent in those
    mutable std::mutex mutex_;
    std::condition_variable wake_;
    bool stop_ = false;
    std::thread thread_;
};

}  // namespace ohref::ref
