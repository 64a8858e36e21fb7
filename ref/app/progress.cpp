#include "ref/app/progress.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

namespace ohref::ref {

namespace {

// The group's cost per million pixels (kPasses, ref/frame/pass_table.h); writing is per MiB below.
double groupCostPerMpx(const std::string& group) {
    const std::optional<GroupId> id = findGroupId(group);
    return kPasses[toIndex(id.value_or(GroupId::Cpu))].costMsPerMpx;
}

std::string seconds(double s) {
    char out[32];
    if (s < 60.0)
        std::snprintf(out, sizeof out, "%.1f s", s);
    else
        std::snprintf(out, sizeof out, "%d min %02d s", static_cast<int>(s / 60.0), static_cast<int>(std::fmod(s, 60.0)));
    return out;
}

}  // namespace

std::vector<ProgressStage> frameStages(const Job& job, const std::vector<PassDesc>& passes, const std::vector<int>& passesRun) {
    const std::vector<BufferDesc> buffers = frameBufferDescs(job);
    std::vector<ProgressStage> stages;
    double bytes = 0.0;
    for (int i : passesRun) {
        const PassDesc& p = passes[i];
        int groupSize = 0;
        for (const PassDesc& q : passes) groupSize += q.group == p.group ? 1 : 0;
        double mpx = 0.0;
        for (const std::string& out : p.outputs) {
            const BufferDesc* b = findBuffer(buffers, out);
            if (b && b->width > 0) mpx = std::max(mpx, static_cast<double>(b->width) * b->height / 1e6);
            if (b) bytes += static_cast<double>(b->width) * b->height * 6.0;  // a rough average pixel size
        }
        stages.push_back({p.name, std::max(0.01, groupCostPerMpx(p.group) * mpx / std::max(1, groupSize))});
    }
    stages.push_back({"write", std::max(0.01, 7.0 * bytes / (1024.0 * 1024.0))});
    return stages;
}

ProgressLine::ProgressLine(bool enabled, std::vector<ProgressStage> stages, int frames)
    : enabled_(enabled), stages_(std::move(stages)), frames_(std::max(1, frames)) {
    for (const ProgressStage& s : stages_) totalWeight_ += s.weight;
    start_ = stageStart_ = std::chrono::steady_clock::now();
    if (enabled_) thread_ = std::thread([this] { run(); });
}

ProgressLine::~ProgressLine() {
    if (!enabled_) return;
    {
        std::lock_guard<std::mutex> lock(mutex_);
        stop_ = true;
    }
    wake_.notify_all();
    thread_.join();
    std::fprintf(stderr, "\r%100s\r", "");
    std::fflush(stderr);
}

void ProgressLine::begin(int frame, int stage) {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto now = std::chrono::steady_clock::now();
    if (frame != frame_) {
        doneWeight_ = 0.0;
        doneSeconds_ = 0.0;
    } else if (stage_ >= 0 && stage_ < static_cast<int>(stages_.size())) {
        doneWeight_ += stages_[stage_].weight;
        doneSeconds_ += std::chrono::duration<double>(now - stageStart_).count();
    }
    frame_ = frame;
    stage_ = stage;
    stageStart_ = now;
}

std::string ProgressLine::line() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return lineLocked();
}

std::string ProgressLine::lineLocked() const {
    const auto now = std::chrono::steady_clock::now();
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    // The share of the current frame: stages done, plus the running one by the rate so far.
    double frameShare = doneWeight_;
    if (stage_ >= 0 && stage_ < static_cast<int>(stages_.size()) && doneWeight_ > 0.0 && doneSeconds_ > 0.0) {
        const double expected = stages_[stage_].weight * doneSeconds_ / doneWeight_;
        const double inStage = std::chrono::duration<double>(now - stageStart_).count();
        frameShare += stages_[stage_].weight * std::min(0.95, inStage / std::max(expected, 1e-6));
    }
    frameShare = totalWeight_ > 0.0 ? std::min(1.0, frameShare / totalWeight_) : 0.0;
    const double share = (frame_ + frameShare) / frames_;
    constexpr int kWidth = 24;
    const int filled = static_cast<int>(share * kWidth);
    std::string bar(kWidth, '.');
    std::fill(bar.begin(), bar.begin() + std::clamp(filled, 0, kWidth), '#');
    char out[256];
    std::string where;
    if (frames_ > 1) where += "frame " + std::to_string(frame_ + 1) + "/" + std::to_string(frames_) + "  ";
    if (stage_ >= 0 && stage_ < static_cast<int>(stages_.size()))
        where += stages_[stage_].name + " (" + std::to_string(stage_ + 1) + "/" + std::to_string(stages_.size()) + ")";
    const std::string left = share > 0.02 ? ", about " + seconds(elapsed * (1.0 - share) / share) + " left" : "";
    std::snprintf(out, sizeof out, "ohref: [%s] %3d %%  %s  %s%s", bar.c_str(), static_cast<int>(share * 100.0), where.c_str(),
                  seconds(elapsed).c_str(), left.c_str());
    return out;
}

void ProgressLine::run() {
    std::unique_lock<std::mutex> lock(mutex_);
    while (!stop_) {
        const std::string text = lineLocked();
        std::fprintf(stderr, "\r%-100s", text.c_str());
        std::fflush(stderr);
        wake_.wait_for(lock, std::chrono::milliseconds(250));
    }
}

}  // namespace ohref::ref
