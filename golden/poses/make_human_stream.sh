#!/usr/bin/env bash
# golden/poses/make_human_stream.sh OHREF: writes human_stream.jsonl beside this script, the pose
# stream of the golden scene human_pose_stream (docs/golden.md "Pose stream scenes"): builtin:human
# streamed at 10 Hz for 0.4 s, its idle clip played 3x fast (the head turns) with jawOpen rising
# 0, 0.2, ... 0.8, each line the PoseFrame `ohref pose` writes for that time (its timestamp is the
# pose time), squeezed onto one line. The committed file is the output; rerun only to remake it.
set -euo pipefail
ohref=${1:?usage: make_human_stream.sh OHREF}
here=$(cd "$(dirname "$0")" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
out="$here/human_stream.jsonl"
: > "$tmp/stream.jsonl"
for k in 0 1 2 3 4; do
  t="0.$k"; [[ $k == 0 ]] && t=0
  printf '{ "pose": { "time": %s, "clips": [ { "name": "idle", "speed": 3 } ], "morphWeights": { "jawOpen": 0.%s } } }\n' \
    "$t" "$((2 * k))" > "$tmp/job$k.json"
  "$ohref" pose "$tmp/job$k.json" -o "$tmp/pose$k.json" > /dev/null
  # The JSON has no strings with blanks: dropping every newline and space keeps it.
  tr -d '\n ' < "$tmp/pose$k.json" >> "$tmp/stream.jsonl"
  echo >> "$tmp/stream.jsonl"
done
mv "$tmp/stream.jsonl" "$out"
echo "wrote $out"
