#!/usr/bin/env bash
# backends/gles/bench_vs.sh BUILD_DIR [FRAMES] [ROUNDS]: ohref and ohref-gles side by side on the
# built-in 1080p frame, in one run. Alternates `ohref bench --frames FRAMES` and
# `ohref-gles --bench FRAMES` ROUNDS times (default 5 frames, 3 rounds, so that a change of load
# on a shared machine hits both alike) and prints, per pass, the median over the rounds of each
# side's median, and the frame's ratio ohref-gles / ohref (docs/gles.md "Speed"). With
# THREADS=N in the environment both sides get N threads: `ohref bench --threads N` and Mesa's
# LP_NUM_THREADS=N for llvmpipe's rasterizer threads (0: llvmpipe renders on the calling thread).
set -euo pipefail
build=${1:?usage: bench_vs.sh BUILD_DIR [FRAMES] [ROUNDS]}
frames=${2:-5}
rounds=${3:-3}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
ohref_threads=()
if [[ -n "${THREADS:-}" ]]; then ohref_threads=(--threads "$THREADS"); export LP_NUM_THREADS="$THREADS"; fi
for ((r = 0; r < rounds; ++r)); do
  "$build/ohref" bench --frames "$frames" "${ohref_threads[@]}" | tail -n +2 >> "$tmp/ohref"
  "$build/backends/gles/ohref-gles" --bench "$frames" | tail -n +2 >> "$tmp/gles"
done
awk -v rounds="$rounds" '
  function median(list,   n, a, i, j, t) {
    n = split(list, a, " ")
    for (i = 1; i <= n; ++i) for (j = i + 1; j <= n; ++j) if (a[j] + 0 < a[i] + 0) { t = a[i]; a[i] = a[j]; a[j] = t }
    return n % 2 ? a[(n + 1) / 2] : (a[n / 2] + a[n / 2 + 1]) / 2
  }
  FNR == 1 { side = (FILENAME ~ /gles$/) ? "gles" : "ohref" }
  { if (!(($1) in seen)) { seen[$1] = 1; order[++passes] = $1 }; ms[side, $1] = ms[side, $1] " " $2 }
  END {
    printf "%-10s %10s %12s   (median ms over %d rounds)\n", "pass", "ohref", "ohref-gles", rounds
    for (i = 1; i <= passes; ++i) {
      p = order[i]
      a = ((("ohref", p) in ms) ? sprintf("%10.2f", median(ms["ohref", p])) : sprintf("%10s", "-"))
      b = ((("gles", p) in ms) ? sprintf("%12.2f", median(ms["gles", p])) : sprintf("%12s", "-"))
      printf "%-10s %s %s\n", p, a, b
    }
    printf "ratio ohref-gles / ohref (frame): %.2f\n", median(ms["gles", "frame"]) / median(ms["ohref", "frame"])
  }' "$tmp/ohref" "$tmp/gles"
