#!/usr/bin/env bash
# Runs every test of ohref (GoogleTest suites registered in CTest) on the Release build.
# Tests that need ../shared/assets skip, saying so, when it is absent.
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${OHREF_BUILD_DIR:-build}
ctest --test-dir "$build_dir" --output-on-failure -j"$(nproc)" "$@"
