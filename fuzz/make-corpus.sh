#!/usr/bin/env bash
# Builds the seed corpora of the fuzz targets (fuzz/*.cpp) under OUT_DIR, from the project's own
# inputs and, when ../shared/assets exists, its small glTF files. Nothing is written into the
# repository: OUT_DIR is normally a temporary folder made by scripts/fuzz.sh.
#   fuzz/make-corpus.sh OUT_DIR [OHREF_BINARY]     # binary default: build-fuzz/ohref
# Makes OUT_DIR/{gltf,job,pose,image,ktx2}:
#   gltf   a one-triangle .gltf with a data: buffer (tests/data/triangle.gltf), it and the built-in human
#          exported as .glb by `ohref export-scene` (each when not larger than
#          OHREF_SEED_MAX_BYTES), the exported triangle compressed by `gltfpack -c`
#          (EXT_meshopt_compression; only where gltfpack is installed), and every .glb or
#          .gltf of ../shared/assets up to that size (a .gltf whose buffers are separate files
#          is still a seed: its JSON is what gets mutated)
#   job    golden/jobs/*.json and the job.json of the export
#   pose   `ohref pose` of the default job and of the golden jobs on builtin:human
#   image  `ohref render --width 16 --height 9` EXR and PNG (quality high and low), and
#          `ohref pass skinning` posed vertices of the built-in human and of the triangle
#   ktx2   a 4x4 BC7_SRGB KTX2 of one mode-6 block, written here byte by byte, and the .ktx2
#          files of ../shared/assets/ktx2 when it exists
# Seeds above OHREF_SEED_MAX_BYTES (default 256 KiB) are left out: they slow every execution
# (the exported human is 15 MB, its posed vertices 800 KB, the frame EXR at high 1.2 MB).
# Committed regression inputs (fuzz/regressions/<target>/) are added to their target's seeds.
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
out=${1:?usage: fuzz/make-corpus.sh OUT_DIR [OHREF_BINARY]}
ohref=$(realpath "${2:-$repo/build-fuzz/ohref}")
max_bytes=${OHREF_SEED_MAX_BYTES:-262144}
mkdir -p "$out"/{gltf,job,pose,image,ktx2}
out=$(cd "$out" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
small() { [[ $(stat -c %s "$1") -le $max_bytes ]]; }
cd "$work"

# glTF: a hand-made triangle (tests/data/triangle.gltf: positions (0,0,0) (1,0,0) (0,1,0), u16
# indices 0 1 2, one untextured material).
cp "$repo/tests/data/triangle.gltf" "$out/gltf/triangle.gltf"
"$ohref" export-scene builtin:human -o export > /dev/null
if small export/human.glb; then cp export/human.glb "$out/gltf/builtin_human.glb"; fi
"$ohref" export-scene "$out/gltf/triangle.gltf" -o export_triangle > /dev/null
cp export_triangle/*.glb "$out/gltf/exported_triangle.glb"
# The exported triangle compressed by gltfpack (EXT_meshopt_compression, KHR_mesh_quantization,
# a placeholder fallback buffer), when gltfpack is installed (Debian: gltfpack).
if command -v gltfpack > /dev/null; then
  gltfpack -i "$out/gltf/exported_triangle.glb" -o "$out/gltf/triangle_meshopt.glb" -c > /dev/null
else
  echo "fuzz corpus gltf: no gltfpack: no meshopt-compressed seed (apt-get install gltfpack)"
fi
if [[ -d "$repo/../shared/assets" ]]; then
  while IFS= read -r -d '' f; do
    if small "$f"; then cp "$f" "$out/gltf/asset_$(basename "$(dirname "$f")")_$(basename "$f")"; fi
  done < <(find "$repo/../shared/assets" \( -name '*.glb' -o -name '*.gltf' \) -print0 | sort -z)
fi

# Jobs.
cp "$repo"/golden/jobs/*.json "$out/job/"
cp export/job.json "$out/job/export_job.json"

# Pose files: those of jobs on the built-in human (what fuzz_pose parses them against).
"$ohref" pose -o "$out/pose/default.json" > /dev/null
for j in "$repo"/golden/jobs/human_*.json; do
  if ! grep -q '"scene"' "$j" || grep -q '"builtin:human"' "$j"; then
    "$ohref" pose "$j" -o "$out/pose/$(basename "$j")" > /dev/null
  fi
done

# Images: a small frame (every buffer as an EXR layer, and the PNG), posed vertices.
"$ohref" render --width 16 --height 9 --quiet -o "$out/image/frame_high.exr" > /dev/null
"$ohref" render --width 16 --height 9 --quality low --quiet -o "$out/image/frame_low.exr" > /dev/null
"$ohref" pass skinning --quiet -o "$out/image/posed.ohpv" > /dev/null
printf '{"scene": "%s"}\n' "$out/gltf/triangle.gltf" > triangle_job.json
"$ohref" pass skinning triangle_job.json --quiet -o "$out/image/triangle.ohpv" > /dev/null
for f in "$out"/image/*; do
  if ! small "$f"; then rm "$f"; fi
done

# KTX2: identifier, header (vkFormat 146, typeSize 1, 4x4, depth 0, layers 0, faces 1, 1 level,
# no supercompression), index (DFD at 104, 44 bytes), level 0 at 160 (16 bytes), the DFD (basic
# block: BC7 model 134, BT.709, sRGB, 4x4 blocks of 16 bytes, one sample), padding, one block.
le32() { printf '\\x%02x\\x%02x\\x%02x\\x%02x' $(($1 & 255)) $(($1 >> 8 & 255)) $(($1 >> 16 & 255)) $(($1 >> 24 & 255)); }
{
  printf '\xabKTX 20\xbb\r\n\x1a\n'
  for v in 146 1 4 4 0 0 1 1 0 104 44 0 0 0 0 0 0 160 0 16 0 16 0; do printf "$(le32 $v)"; done
  for v in 44 0 $((2 | 40 << 16)) $((134 | 1 << 8 | 2 << 16)) $((3 | 3 << 8)) 16 0 $((127 << 16)) 0 0 0  0 0 0; do
    printf "$(le32 $v)"
  done
  printf "$(le32 $((0x40 | 0x91 << 8 | 0x2c << 16 | 0xe7 << 24)))$(le32 0x5a3c1f08)$(le32 0x0d6b2e97)$(le32 0xc4f0813b)"
} > "$out/ktx2/bc7_srgb_4x4.ktx2"
if [[ -d "$repo/../shared/assets/ktx2" ]]; then cp "$repo"/../shared/assets/ktx2/*.ktx2 "$out/ktx2/"; fi

# Committed regression inputs.
for t in gltf job pose image ktx2; do
  if [[ -d "$repo/fuzz/regressions/$t" ]]; then cp "$repo/fuzz/regressions/$t"/* "$out/$t/" 2>/dev/null || true; fi
done
for t in gltf job pose image ktx2; do
  echo "fuzz corpus $t: $(ls "$out/$t" | wc -l) files, $(du -sk "$out/$t" | cut -f1) KiB"
done
