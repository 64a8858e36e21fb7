#!/usr/bin/env bash
# backends/webgl/diff_golden.sh BUILD_DIR OUT_DIR: renders every golden job that needs no ../shared
# (scene and environment builtin) with ohref and with the WebGL 2 port in headless Chromium on
# SwiftShader (ohref-gles --export-webgl, then run.mjs), and diffs them pass by pass, twice
# (docs/backends.md §5c):
#   whole frames with backends/webgl/tolerances-swiftshader.json (<job>.json);
#   the post passes on the port's own inputs: ohref renders the frame from the first post pass
#   (sss_blur_h; tonemap at low; dof with DoF) with the capture's buffers (`render --from P --inputs`), and
#   the capture's post layers must match it within tolerances-swiftshader-post.json (<job>.post.json).
# Writes OUT_DIR/<job>.{ref,webgl,post}.exr and the JSON; prints each summary. Exit 1 when a layer
# of some job is out of tolerance, 2 on trouble; 0, saying so on stderr, when Chromium, node or
# backends/webgl/node_modules is missing (the port is optional).
# OHREF_WEBGL_JOBS: the job names to run (default: all builtin ones); OHREF_WEBGL_PROFILE: the
# implementation profile ohref renders with and exports the IBL maps with (docs/profiles.md;
# default swiftshader, measured by run.mjs --page probe.html; "reference": ohref's own frame, then
# with OHREF_WEBGL_DIAG=half-toward-zero); OHREF_WEBGL_DIAG: run.mjs --diag (default none: the
# engine's frame as it is); OHREF_WEBGL_TOLERANCES: another tolerance file for whole frames.
# The jobs of pose stream scenes are skipped, saying so (backends/gles/diff_golden.sh diffs them).
set -uo pipefail
build=${1:?usage: diff_golden.sh BUILD_DIR OUT_DIR}
out=${2:?usage: diff_golden.sh BUILD_DIR OUT_DIR}
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
chromium=${OHREF_CHROMIUM:-/usr/lib/chromium/chromium}
if [[ ! -x $chromium ]]; then echo "webgl diff_golden: skipped: $chromium is not installed (apt-get install chromium)" >&2; exit 0; fi
if ! command -v node > /dev/null; then echo "webgl diff_golden: skipped: node is not installed" >&2; exit 0; fi
if [[ ! -d $here/node_modules/playwright-core ]]; then echo "webgl diff_golden: skipped: $here/node_modules is missing (npm ci there)" >&2; exit 0; fi
if [[ ! -x $build/backends/gles/ohref-gles ]]; then echo "webgl diff_golden: $build/backends/gles/ohref-gles is not built (it writes the export)" >&2; exit 2; fi
mkdir -p "$out"
status=0
for job in "$root"/golden/jobs/*.json; do
  name=$(basename "$job" .json)
  # Only the jobs on builtin:human in builtin:studio (the others need ../shared assets).
  if grep -q '"\.\./' "$job"; then echo "skip $name (needs ../shared)"; continue; fi
  if [[ -n ${OHREF_WEBGL_JOBS:-} && " $OHREF_WEBGL_JOBS " != *" $name "* ]]; then continue; fi
  # A job of the pose stream scenes (`ohref golden list`, docs/golden.md) takes its pose from a
  # stream: ohref-gles's diff_golden.sh covers those; the port is not given one.
  if "$build/ohref" golden list --golden "$root/golden" | awk -F'\t' -v j="jobs/$name.json" 'NF > 2 && $2 == j { f = 1 } END { exit !f }'; then
    echo "skip $name (a pose stream scene: diffed by backends/gles/diff_golden.sh only)"; continue
  fi
  profile=${OHREF_WEBGL_PROFILE:-swiftshader}
  "$build/ohref" render "$job" -o "$out/$name.ref.exr" --quiet --profile "$profile" || exit 2
  "$build/backends/gles/ohref-gles" "$job" --export-webgl "$out/$name.export" --quiet --profile "$profile" || exit 2
  diag=${OHREF_WEBGL_DIAG:-none}
  [[ $diag == none ]] && diag=
  node "$here/run.mjs" "$out/$name.export" -o "$out/$name.webgl.exr" --quiet --diag "$diag" 2> "$out/$name.log" || { cat "$out/$name.log" >&2; exit 2; }
  rm -rf "$out/$name.export"
  echo "== $name"
  "$build/ohref" diff "$out/$name.webgl.exr" "$out/$name.ref.exr" --layer all \
      --tolerances "${OHREF_WEBGL_TOLERANCES:-$here/tolerances-swiftshader.json}" --json "$out/$name.json"
  rc=$?
  if ((rc == 2)); then exit 2; fi
  if ((rc == 1)); then status=1; fi
  first=sss_blur_h
  grep -q '"quality": *"low"' "$job" && first=tonemap
  # DoF's mask pass reads triangle_id, which a forward renderer has not: from dof there (the SSS
  # and bloom passes are isolated in the other high jobs).
  grep -q '"dof"' "$job" && first=dof
  "$build/ohref" render "$job" --from $first --inputs "$out/$name.webgl.exr" -o "$out/$name.post.exr" --quiet --profile "$profile" || exit 2
  echo "-- $name: post passes from $first on the port's own inputs"
  "$build/ohref" diff "$out/$name.webgl.exr" "$out/$name.post.exr" --layer all \
      --tolerances "$here/tolerances-swiftshader-post.json" --json "$out/$name.post.json" | grep -v -E '^[a-z_0-9]+: (PASS [0-9]|only in the test)'
  rc=${PIPESTATUS[0]}
  if ((rc == 2)); then exit 2; fi
  if ((rc == 1)); then status=1; fi
done
exit $status
