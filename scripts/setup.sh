#!/usr/bin/env bash
# Installs exactly what ohref needs from Debian 12's packages and builds it (Release) in build/.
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
  libgtest-dev libgmock-dev libbenchmark-dev
  fonts-dejavu-core                      # the labels of `ohref render --passes-sheet`
  libegl-dev libgles-dev libegl-mesa0 libgl1-mesa-dri  # ohref-gles on Mesa llvmpipe (optional)
)
if [[ "${CXX:-}" == *clang* ]]; then packages+=(clang); fi

. scripts/install-packages.sh
install_packages "${packages[@]}"

build_dir=${OHREF_BUILD_DIR:-build}
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release
cmake --build "$build_dir" -j"$(nproc)"
