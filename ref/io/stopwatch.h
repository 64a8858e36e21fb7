// ref/io/stopwatch.h: ohref's one wall-clock timer (pass timings, `--stats`, `ohref bench`, the
// golden check's durations, the progress line). Timings are reported, never fed into a result.
#pragma once

#include <chrono>

namespace ohref::ref {

class Stopwatch {
  public:
    Stopwatch() : start_(std::chrono::steady_clock::now()) {}
    void restart() { start_ = std::chrono::steady_clock::now(); }
    double ms() const { return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start_).count(); }
    double seconds() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(); }

  private:
    std::chrono::steady_clock::time_point start_;
};

// Runs f() and returns its wall time in milliseconds.
template <class F>
double timeMs(F&& f) {
    const Stopwatch watch;
    f();
    return watch.ms();
}

}  // namespace ohref::ref
