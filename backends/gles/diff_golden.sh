#!/usr/bin/env bash
# backends/gles/diff_golden.sh BUILD_DIR OUT_DIR: renders every golden job that needs no ../shared
# (scene and environment builtin) with ohref and with ohref-gles, and diffs them pass by pass
# with backends/gles/tolerances.json (docs/gles.md). Writes OUT_DIR/<job>.{ref,gles}.exr and
# OUT_DIR/<job>.json (ohref diff --json); prints each job's summary. Exit 1 when a layer of
# some job is out of tolerance, 2 on trouble. OHREF_GLES_FLAGS adds flags to every ohref-gles
# run (e.g. "--snap-vertices --explicit-lod", the diagnostics of docs/gles.md);
# OHREF_GLES_TOLERANCES another tolerance file (CI: tolerances-llvmpipe.json, docs/gles.md "CI gate").
# A job NAME with a file of its own beside it, <tolerances without .json>.NAME.json, is diffed
# with that one instead (tolerances-llvmpipe.human_ktx2.json: docs/gles.md, the KTX2 job).
# OHREF_GLES_PROFILE: the implementation profile both sides render with (docs/profiles.md;
# default llvmpipe, measured by `ohref-gles --probe`; "reference" for ohref's own frame).
set -uo pipefail
build=${1:?usage: diff_golden.sh BUILD_DIR OUT_DIR}
out=${2:?usage: diff_golden.sh BUILD_DIR OUT_DIR}
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
mkdir -p "$out"
status=0
for job in "$root"/golden/jobs/*.json; do
  name=$(basename "$job" .json)
  # Only the jobs on builtin:human in builtin:studio (the others need ../shared assets).
  if grep -q '"\.\./' "$job"; then echo "skip $name (needs ../shared)"; continue; fi
  profile=${OHREF_GLES_PROFILE:-llvmpipe}
  "$build/ohref" render "$job" -o "$out/$name.ref.exr" --quiet --profile "$profile" || exit 2
  # shellcheck disable=SC2086 # the flags are words
  "$build/backends/gles/ohref-gles" "$job" -o "$out/$name.gles.exr" --quiet --profile "$profile" ${OHREF_GLES_FLAGS:-} || exit 2
  echo "== $name"
  tolerances=${OHREF_GLES_TOLERANCES:-$here/tolerances.json}
  if [[ -f ${tolerances%.json}.$name.json ]]; then tolerances=${tolerances%.json}.$name.json; fi
  "$build/ohref" diff "$out/$name.gles.exr" "$out/$name.ref.exr" --layer all \
      --tolerances "$tolerances" --json "$out/$name.json"
  rc=$?
  if ((rc == 2)); then exit 2; fi
  if ((rc == 1)); then status=1; fi
done
exit $status
