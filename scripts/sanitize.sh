#!/usr/bin/env bash
# The test suite under the sanitizers (docs/robustness.md).
#   scripts/sanitize.sh            # both steps
#   scripts/sanitize.sh asan       # only AddressSanitizer + UndefinedBehaviorSanitizer
#   scripts/sanitize.sh tsan       # only ThreadSanitizer
# 1. build-asan: clang++, OHREF_SANITIZE=address,undefined at -O1, every target, and the WHOLE
#    ctest suite run there (leaks included), in random order (CI's second order of the suite). The same build has OHREF_FUZZ=ON, so the libFuzzer
#    targets come with it: `OHREF_FUZZ_BUILD_DIR=build-asan scripts/fuzz.sh N` then builds
#    nothing but links the targets (one sanitizer build for CI instead of two).
# 2. build-tsan: clang++, OHREF_SANITIZE=thread, only the test programs that hold the threaded
#    tests, and those tests (every test named *Thread*: the frame, every preset and the
#    rasterizer, shadows, IBL, textures and the post passes at 1 and several thread counts)
#    under ThreadSanitizer, with scripts/tsan.supp (races inside oneTBB's own, uninstrumented
#    code only), and tests/tsan_canary.cpp: a deliberate race between two chunks of
#    ohref::parallelFor that must be reported, so the step is shown able to fail.
# Needs clang and libclang-rt-14-dev (installed as scripts/fuzz.sh does) and scripts/setup.sh's
# packages. Exits non-zero on any failing test or sanitizer report.
set -euo pipefail
cd "$(dirname "$0")/.."
steps=("${@:-asan tsan}")
steps=(${steps[*]})
jobs=${OHREF_SANITIZE_JOBS:-$(nproc)}

packages=(clang libclang-rt-14-dev)
. scripts/install-packages.sh
install_packages "${packages[@]}"

# A sanitizer report fails its test: ASan and UBSan abort at the first one
# (-fno-sanitize-recover=all), TSan exits 66 at the end of a process that reported one.
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$PWD/scripts/lsan.supp}  # third-party leaks only (scripts/lsan.supp)
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}

# Left out under ASan: the memory plan's check against the measured ru_maxrss (ASan's shadow
# memory, redzones and quarantine make the process ~1.7x its size; it measures the allocator,
# not ohref). It runs in every other build.
asan_excluded='^MemoryPlan\.EstimateIsWithinAQuarterOfTheMeasuredPeak$'

for step in "${steps[@]}"; do
  case $step in
    asan)
      cmake -S . -B build-asan -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
        -DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -DOHREF_SANITIZE=address,undefined -DOHREF_FUZZ=ON > /dev/null
      cmake --build build-asan -j"$jobs"
      ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1} \
        ctest --test-dir build-asan --output-on-failure -j"$jobs" --timeout 1500 --schedule-random -E "$asan_excluded|^Gles"
      # The GLES backend's tests with leak detection off: Mesa's driver (loaded with dlopen, its
      # shaders JIT-compiled) keeps allocations until exit that LeakSanitizer cannot attribute;
      # ASan's and UBSan's checks of every access stay on.
      ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=0:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1} \
        ctest --test-dir build-asan --output-on-failure -j"$jobs" --timeout 1500 -R "^Gles" --no-tests=ignore
      ;;
    tsan)
      cmake -S . -B build-tsan -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
        -DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -DOHREF_SANITIZE=thread > /dev/null
      cmake --build build-tsan -j"$jobs" --target raster_tests shading_tests post_tests io_tests scene_tests pose_tests frame_tests verify_tests verify_embree_tests integration_tests tsan_canary
      TSAN_OPTIONS=${TSAN_OPTIONS:-halt_on_error=1:second_deadlock_stack=1:suppressions=$PWD/scripts/tsan.supp} \
        ctest --test-dir build-tsan --output-on-failure -j"$jobs" --timeout 1500 -R 'Thread'
      ;;
    *) echo "scripts/sanitize.sh: unknown step '$step' (expected asan, tsan)" >&2; exit 2 ;;
  esac
done
