// ref/app/bench_compare.h: `ohref bench --compare OTHER` (docs/cli.md): this binary's and
// another's per-pass medians from alternating runs on one machine, and their ratios.
//
// Timings on a shared machine drift (other work, clocks, caches), so the two binaries are never
// timed in separate batches: each run is a subprocess `bench JOB --frames 1 --json FILE` (one
// warm-up frame, one timed), in the order A B B A A B B A ... (A this binary, B the other), which
// cancels a drift that is linear over a pair of rounds. The figures are the medians over the
// runs of each side; the ratio is other / this (above 1: the other is slower). Each run's whole
// wall time, start-up, scene load and warm-up included, is reported as "process". A binary too
// old for `--json` is read from the table `bench` prints instead.
#pragma once

#include "ref/app/options.h"

#include <string>
#include <vector>

namespace ohref::ref {

// The median of `v` (the mean of the middle two for an even count; 0 for none).
double benchMedian(std::vector<double> v);

// Runs `runs` rounds of both binaries with the job and overrides of `o`; prints the table;
// writes it as JSON to `jsonOut` when not empty. Exit 0; InputError (exit 2) when OTHER is not
// an executable or a run fails (its exit status and the end of its stderr).
int commandBenchCompare(const RenderOptions& o, int runs, const std::string& other, const std::string& jsonOut);

}  // namespace ohref::ref
