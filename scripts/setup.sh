#!/usr/bin/env bash
# Installs exactly what ohref needs from Debian 12's packages and builds it (Release) in build/;
# with npm present, also the WebGL port's runner (npm ci in backends/webgl).
#   scripts/setup.sh            # apt-get install + configure + build
#   CXX=clang++ scripts/setup.sh  # the same with clang (installs clang too)
# Needs root (or sudo) for apt-get. Safe to run again.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  build-essential cmake pkg-config
  libglm-dev libembree-dev libtbb-dev
  libopenimageio-dev openimageio-tools   # OIIO's CMake config requires its tools to exist
  libopenexr-dev libimath-dev
  libtinygltf-dev nlohmann-json3-dev libcli11-dev
  libmeshoptimizer-dev                   # EXT_meshopt_compression (docs/scene.md)
  libssl-dev                             # SHA-256 (libcrypto's EVP digests)
  libzstd-dev                            # KTX2 textures with Zstandard supercompression
  libhwy-dev                             # Highway: the post passes' vector forms
  libgtest-dev libgmock-dev libbenchmark-dev
  fonts-dejavu-core                      # the labels of `ohref render --passes-sheet`
  libegl-dev libgles-dev libegl-mesa0 libgl1-mesa-dri  # ohref-gles on Mesa llvmpipe (optional)
  chromium                               # the WebGL 2 port, headless on SwiftShader (optional)
)
if [[ "${CXX:-}" == *clang* ]]; then packages+=(clang); fi

. scripts/install-packages.sh
install_packages "${packages[@]}"

build_dir=${OHREF_BUILD_DIR:-build}
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release
cmake --build "$build_dir" -j"$(nproc)"

# The WebGL 2 port's runner (backends/webgl: playwright-core, pinned by its package-lock.json).
# Optional: without node or the npm registry its tests and CI steps skip, saying so.
if command -v npm > /dev/null; then
  (cd backends/webgl && npm ci --no-audit --no-fund) ||
    echo "setup: skipped npm ci in backends/webgl (no npm registry?): the WebGL port's tests will skip" >&2
else
  echo "setup: node/npm not installed: the WebGL port's tests will skip (apt-get install nodejs npm, then npm ci in backends/webgl)" >&2
fi
