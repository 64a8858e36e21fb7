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
# A pose stream scene (docs/golden.md "Pose stream scenes", listed by `ohref golden list`) is
# diffed under its scene name: ohref renders its frame through `render --frames F:F --poses`,
# ohref-gles the PoseFrames `ohref pose --poses --frame F --character K` writes for it, one per
# character (`--pose K=FILE`).
set -uo pipefail
build=${1:?usage: diff_golden.sh BUILD_DIR OUT_DIR}
out=${2:?usage: diff_golden.sh BUILD_DIR OUT_DIR}
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
mkdir -p "$out"
status=0
# NAME JOB POSES FRAME FPS HOLD of the pose stream scenes (tab-separated).
streams=$("$build/ohref" golden list --golden "$root/golden" | awk -F'\t' 'NF > 2') || exit 2
diff_one() {  # NAME REF.exr GLES.exr
  echo "== $1"
  tolerances=${OHREF_GLES_TOLERANCES:-$here/tolerances.json}
  if [[ -f ${tolerances%.json}.$1.json ]]; then tolerances=${tolerances%.json}.$1.json; fi
  "$build/ohref" diff "$3" "$2" --layer all --tolerances "$tolerances" --json "$out/$1.json"
  rc=$?
  if ((rc == 2)); then exit 2; fi
  if ((rc == 1)); then status=1; fi
}
for job in "$root"/golden/jobs/*.json; do
  name=$(basename "$job" .json)
  # A job that only pose stream scenes use is diffed below, with its streams' poses.
  if [[ -n $streams ]] && awk -F'\t' -v j="jobs/$name.json" '$2 == j { found = 1 } END { exit !found }' <<< "$streams"; then
    continue
  fi
  # Only the jobs on builtin:human in builtin:studio (the others need ../shared assets).
  if grep -q '"\.\./' "$job"; then echo "skip $name (needs ../shared)"; continue; fi
  profile=${OHREF_GLES_PROFILE:-llvmpipe}
  "$build/ohref" render "$job" -o "$out/$name.ref.exr" --quiet --profile "$profile" || exit 2
  # shellcheck disable=SC2086 # the flags are words
  "$build/backends/gles/ohref-gles" "$job" -o "$out/$name.gles.exr" --quiet --profile "$profile" ${OHREF_GLES_FLAGS:-} || exit 2
  diff_one "$name" "$out/$name.ref.exr" "$out/$name.gles.exr"
done
while IFS=$'\t' read -r name job poses frame fps hold; do
  [[ -n $name ]] || continue
  if grep -q '"\.\./' "$root/golden/$job"; then echo "skip $name (needs ../shared)"; continue; fi
  profile=${OHREF_GLES_PROFILE:-llvmpipe}
  holds=(); if [[ $hold == hold-last ]]; then holds=(--poses-hold-last); fi
  "$build/ohref" render "$root/golden/$job" --frames "$frame:$frame" --fps "$fps" --poses "$root/golden/$poses" "${holds[@]}" \
      -o "$out/$name.ref.%d.exr" --quiet --profile "$profile" || exit 2
  # One PoseFrame per character, K = 0, 1, ... until `ohref pose` says K names no character.
  pose_args=()
  for ((k = 0; ; k++)); do
    if ! msg=$("$build/ohref" pose "$root/golden/$job" --poses "$root/golden/$poses" --frame "$frame" --fps "$fps" "${holds[@]}" \
        --character "$k" -o "$out/$name.pose$k.json" 2>&1 > /dev/null); then
      if ((k > 0)) && [[ $msg == *"--character $k: names no character"* ]]; then break; fi
      echo "$msg" >&2; exit 2
    fi
    pose_args+=(--pose "$k=$out/$name.pose$k.json")
  done
  # shellcheck disable=SC2086 # the flags are words
  "$build/backends/gles/ohref-gles" "$root/golden/$job" "${pose_args[@]}" -o "$out/$name.gles.exr" --quiet \
      --profile "$profile" ${OHREF_GLES_FLAGS:-} || exit 2
  diff_one "$name" "$out/$name.ref.$frame.exr" "$out/$name.gles.exr"
done <<< "$streams"
exit $status
