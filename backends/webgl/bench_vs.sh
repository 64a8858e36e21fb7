#!/usr/bin/env bash
# backends/webgl/bench_vs.sh BUILD_DIR [FRAMES] [ROUNDS]: ohref, ohref-gles (llvmpipe) and the
# WebGL 2 port (Chromium on SwiftShader) side by side on the built-in 1080p frame, in one run.
# Alternates `ohref bench --frames FRAMES`, `ohref-gles --bench FRAMES` and `run.mjs --bench
# FRAMES` (each: FRAMES frames after one warm-up, the median ms per pass; the GPU waited for after
# every pass, read-backs excluded) ROUNDS times (default 3 frames, 2 rounds) and prints per pass
# the median over the rounds of each side's median (docs/backends.md §5c "Speed").
set -euo pipefail
build=${1:?usage: bench_vs.sh BUILD_DIR [FRAMES] [ROUNDS]}
frames=${2:-3}
rounds=${3:-2}
here=$(cd "$(dirname "$0")" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$build/backends/gles/ohref-gles" --export-webgl "$tmp/export" --quiet
for ((r = 0; r < rounds; ++r)); do
  "$build/ohref" bench --frames "$frames" | tail -n +2 >> "$tmp/ohref"
  "$build/backends/gles/ohref-gles" --bench "$frames" | tail -n +2 >> "$tmp/gles"
  node "$here/run.mjs" "$tmp/export" --bench "$frames" --quiet | grep -v '^run.mjs' | sed 's/ ms$//' >> "$tmp/webgl"
done
awk -v rounds="$rounds" '
  function median(list,   n, a, i, j, t) {
    n = split(list, a, " ")
    for (i = 1; i <= n; ++i) for (j = i + 1; j <= n; ++j) if (a[j] + 0 < a[i] + 0) { t = a[i]; a[i] = a[j]; a[j] = t }
    return n % 2 ? a[(n + 1) / 2] : (a[n / 2] + a[n / 2 + 1]) / 2
  }
  FNR == 1 { side = (FILENAME ~ /gles$/) ? "gles" : (FILENAME ~ /webgl$/) ? "webgl" : "ohref" }
  { if (!(($1) in seen)) { seen[$1] = 1; order[++passes] = $1 }; ms[side, $1] = ms[side, $1] " " $2 }
  END {
    printf "%-10s %10s %12s %12s   (median ms over %d rounds)\n", "pass", "ohref", "ohref-gles", "webgl", rounds
    for (i = 1; i <= passes; ++i) {
      p = order[i]
      printf "%-10s", p
      split("ohref gles webgl", sides, " ")
      for (s = 1; s <= 3; ++s) {
        w = s == 1 ? 10 : 12
        if ((sides[s], p) in ms) printf " %*.2f", w, median(ms[sides[s], p]); else printf " %*s", w, "-"
      }
      printf "\n"
    }
  }' "$tmp/ohref" "$tmp/gles" "$tmp/webgl"
