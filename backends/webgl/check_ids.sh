#!/usr/bin/env bash
# backends/webgl/check_ids.sh BUILD_DIR OUT_DIR [WIDTH HEIGHT [MIN_AGREEMENT]]: the rasterization
# check of the WebGL 2 port: flat triangle IDs of the built-in default job (1920x1080 unless
# given) rendered in headless Chromium on SwiftShader (ohref-gles --mode ids --export-webgl, then
# run.mjs --mode ids), compared with ohref's rasterizer by `ohref-gles --check-ids`: every
# disagreement on an edge, and at least MIN_AGREEMENT (default 0.999, docs/backends.md §5c,
# SwiftShader snaps vertices to 1/16 pixel) of the covered pixels agreeing. Exit 1 when it
# fails, 2 on trouble; 0, saying so on stderr, when Chromium, node or node_modules is missing.
set -uo pipefail
build=${1:?usage: check_ids.sh BUILD_DIR OUT_DIR [WIDTH HEIGHT [MIN_AGREEMENT]]}
out=${2:?usage: check_ids.sh BUILD_DIR OUT_DIR [WIDTH HEIGHT [MIN_AGREEMENT]]}
width=${3:-1920}
height=${4:-1080}
min=${5:-0.999}
here=$(cd "$(dirname "$0")" && pwd)
chromium=${OHREF_CHROMIUM:-/usr/lib/chromium/chromium}
if [[ ! -x $chromium ]]; then echo "webgl check_ids: skipped: $chromium is not installed (apt-get install chromium)" >&2; exit 0; fi
if ! command -v node > /dev/null; then echo "webgl check_ids: skipped: node is not installed" >&2; exit 0; fi
if [[ ! -d $here/node_modules/playwright-core ]]; then echo "webgl check_ids: skipped: $here/node_modules is missing (npm ci there)" >&2; exit 0; fi
gles=$build/backends/gles/ohref-gles
mkdir -p "$out"
"$gles" --mode ids --width "$width" --height "$height" --export-webgl "$out/ids-export" --quiet || exit 2
node "$here/run.mjs" "$out/ids-export" --mode ids -o "$out/ids-${width}x${height}.exr" --quiet || exit 2
rm -rf "$out/ids-export"
"$gles" --width "$width" --height "$height" --check-ids "$out/ids-${width}x${height}.exr" --min-agreement "$min" \
    --profile "${OHREF_WEBGL_PROFILE:-swiftshader}"
