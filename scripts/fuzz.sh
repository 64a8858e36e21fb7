#!/usr/bin/env bash
# Runs every libFuzzer target of fuzz/ for a bounded time (docs/robustness.md).
#   scripts/fuzz.sh [SECONDS_PER_TARGET]         # default 30
#   OHREF_FUZZ_TARGETS="fuzz_job fuzz_pose" scripts/fuzz.sh 60   # only some targets
#   OHREF_FUZZ_BUILD_DIR=build-asan scripts/fuzz.sh 20           # reuse scripts/sanitize.sh's build
# Installs clang and its runtimes (libclang-rt-14-dev) if missing, builds the targets with clang
# (ASan + UBSan + libFuzzer) in build-fuzz, makes the seed corpora in a temporary folder
# (fuzz/make-corpus.sh) and runs each target with -max_total_time. Exits non-zero on any crash,
# leak, sanitizer report, out-of-memory or timeout; the input that caused it is saved in
# ${OHREF_FUZZ_FINDINGS:-BUILD_DIR/fuzz-findings}/<target>/ (crash-*, leak-*, timeout-*, oom-*), ready to
# be committed as fuzz/regressions/<target>/<name> with a test in tests/robustness_test.cpp.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-30}
build_dir=${OHREF_FUZZ_BUILD_DIR:-build-fuzz}
findings=$(mkdir -p "${OHREF_FUZZ_FINDINGS:-$build_dir/fuzz-findings}" && cd "${OHREF_FUZZ_FINDINGS:-$build_dir/fuzz-findings}" && pwd)
targets=(${OHREF_FUZZ_TARGETS:-fuzz_gltf fuzz_job fuzz_pose fuzz_image fuzz_ktx2})
jobs=${OHREF_FUZZ_JOBS:-$(nproc)}

# Packages, as scripts/setup.sh installs them (the rest of ohref's come from there).
packages=(clang libclang-rt-14-dev gltfpack)  # gltfpack: the meshopt seed (fuzz/make-corpus.sh)
. scripts/install-packages.sh
install_packages "${packages[@]}"

# Build: the targets and the ohref binary that makes the corpora.
cmake -S . -B "$build_dir" -DCMAKE_CXX_COMPILER=clang++ -DOHREF_SANITIZE=address,undefined -DOHREF_FUZZ=ON \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo > /dev/null
cmake --build "$build_dir" -j"$jobs" --target ohref "${targets[@]}"

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export OHREF_CACHE_DIR=${OHREF_CACHE_DIR:-$PWD/$build_dir/Testing/ibl-cache}  # shared with ctest in that dir
# The corpora are the project's own outputs: any ohref makes the same bytes, so a Release
# build (OHREF_CORPUS_OHREF, e.g. build/ohref) makes them faster than the sanitizer build.
fuzz/make-corpus.sh "$work/corpus" "${OHREF_CORPUS_OHREF:-$build_dir/ohref}"

# Leaks count; UBSan and ASan stop at the first report (OHREF_SANITIZE builds with
# -fno-sanitize-recover=all). Symbolized stacks for the log.
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$PWD/scripts/lsan.supp}  # third-party leaks only (scripts/lsan.supp)
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:symbolize=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
status=0
summary=()
for t in "${targets[@]}"; do
  kind=${t#fuzz_}
  # A fixed seed (OHREF_FUZZ_SEED, default 1; 0 = random) makes a CI run repeat the same
  # mutations, so a finding shows up on every run until it is fixed, not one run in many.
  args=(-seed="${OHREF_FUZZ_SEED:-1}" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1
        -artifact_prefix="$findings/$t/")
  if [[ $kind == gltf ]]; then args+=(-dict=fuzz/gltf.dict); fi
  mkdir -p "$findings/$t" "$work/new/$t"
  echo "== $t: ${seconds}s, seeds from $work/corpus/$kind"
  log="$work/$t.log"
  rc=0
  "$build_dir/$t" "${args[@]}" "$work/new/$t" "$work/corpus/$kind" > "$log" 2>&1 || rc=$?
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  if ((rc != 0)); then
    status=1
    tail -n 60 "$log"
    summary+=("$t: FAILED (exit $rc) after ${execs:-?} executions; inputs in $findings/$t/")
  else
    summary+=("$t: ok, ${execs:-?} executions, $(ls "$work/new/$t" | wc -l) new corpus inputs")
  fi
done
rmdir "$findings"/* "$findings" 2>/dev/null || true
echo "== fuzz summary (${seconds}s per target)"
printf '  %s\n' "${summary[@]}"
exit $status
