#!/usr/bin/env bash
# The GLBs ohref writes through the Khronos glTF-Validator (docs/backends.md "export-scene").
#   tools/gltf-validate/check-exports.sh [--no-assets] OHREF_BINARY [OUT_DIR]
# Exports builtin:human, a one-triangle glTF with no texture, skin or morph target, and, when
# ../shared/assets exists and --no-assets is not given (CTest's GltfValidator test gives it), the
# shared assets listed below, each with `ohref export-scene` into
# OUT_DIR (default: a new temporary folder, removed at the end), then runs validate.mjs on every
# GLB: exit 0 when none has an error or a warning outside its allowed list, else 1.
# Exit 77 (CTest's skip) when node or this folder's node_modules (`npm ci`) is missing.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/../.." && pwd)
with_assets=1
if [[ "${1:-}" == --no-assets ]]; then with_assets=0; shift; fi
ohref=$(realpath "${1:?usage: check-exports.sh [--no-assets] OHREF_BINARY [OUT_DIR]}")
if ! command -v node > /dev/null; then
  echo "check-exports: skipped: node is not installed"; exit 77
fi
if [[ ! -d "$here/node_modules/gltf-validator" ]]; then
  echo "check-exports: skipped: no $here/node_modules (run npm ci there)"; exit 77
fi
if [[ -n "${2:-}" ]]; then
  out=$2; rm -rf "$out"; mkdir -p "$out"
else
  out=$(mktemp -d); trap 'rm -rf "$out"' EXIT
fi

"$ohref" export-scene builtin:human -o "$out/human" > /dev/null
# tests/data/triangle.gltf: one triangle, no texture, skin or morph target.
"$ohref" export-scene "$repo/tests/data/triangle.gltf" -o "$out/triangle" > /dev/null

# Re-exported shared assets. RobotExpressive's own WEIGHTS_0 do not sum to 1 (752
# ACCESSOR_WEIGHTS_NON_NORMALIZED errors in the asset); the loader normalises them, and the
# export writes the weights ohref renders.
assets="$repo/../shared/assets"
if ((with_assets)) && [[ -d "$assets" ]]; then
  for a in facecap_arkit52/facecap_decoded.glb rpm_brunette_arkit52/brunette-t.glb \
           LeePerrySmith_head/LeePerrySmith.glb CesiumMan/CesiumMan.glb Fox/Fox.glb \
           DamagedHelmet/DamagedHelmet.glb NormalTangentTest/NormalTangentTest.glb \
           RobotExpressive/RobotExpressive.glb \
           SimpleSkin/SimpleSkin.gltf TextureTransformTest/TextureTransformTest.gltf \
           morph_conformance/AnimatedMorphCube/glTF/AnimatedMorphCube.gltf \
           morph_conformance/MorphStressTest/glTF/MorphStressTest.gltf; do
    if [[ -f "$assets/$a" ]]; then
      name=$(basename "${a%.*}")
      "$ohref" export-scene "$assets/$a" -o "$out/$name" > /dev/null 2> "$out/$name.log" ||
        { cat "$out/$name.log"; exit 1; }
    fi
  done
else
  echo "check-exports: builtin:human and the triangle only (--no-assets, or no $assets)"
fi

shopt -s nullglob
node "$here/validate.mjs" "$out"/*/*.glb
