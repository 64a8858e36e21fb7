#!/usr/bin/env bash
# golden/poses/make_two_humans_stream.sh OHREF: writes two_humans_stream.jsonl beside this script,
# the keyed pose stream of the golden scene two_humans_pose_stream (docs/golden.md "Pose stream
# scenes"): two builtin:humans streamed at 10 Hz for 0.4 s, one line a time, each line
# {"timestamp": t, "characters": {"left": POSE, "1": POSE}} (character 0 keyed by its name,
# character 1 by its index). The left one plays the idle clip 3x fast with jawOpen rising 0, 0.2,
# ... 0.8; the right one plays it 2x fast from 0.5 s on with both mouth corners smiling 0.8 down to
# 0.4. Each POSE is the PoseFrame `ohref pose` writes for a one-character job at that time, without
# its timestamp (the line's, the same double for both). Needs jq. The committed file is the output;
# rerun only to remake it.
set -euo pipefail
ohref=${1:?usage: make_two_humans_stream.sh OHREF}
here=$(cd "$(dirname "$0")" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
out="$here/two_humans_stream.jsonl"
: > "$tmp/stream.jsonl"
for k in 0 1 2 3 4; do
  t="0.$k"; [[ $k == 0 ]] && t=0
  printf '{ "pose": { "time": %s, "clips": [ { "name": "idle", "speed": 3 } ], "morphWeights": { "jawOpen": 0.%s } } }\n' \
    "$t" "$((2 * k))" > "$tmp/left$k.json"
  printf '{ "pose": { "time": %s, "clips": [ { "name": "idle", "speed": 2, "offset": 0.5 } ], "morphWeights": { "mouthSmileLeft": 0.%s, "mouthSmileRight": 0.%s } } }\n' \
    "$t" "$((8 - k))" "$((8 - k))" > "$tmp/right$k.json"
  "$ohref" pose "$tmp/left$k.json" -o "$tmp/left$k.pose.json" > /dev/null
  "$ohref" pose "$tmp/right$k.json" -o "$tmp/right$k.pose.json" > /dev/null
  jq -c -n --slurpfile a "$tmp/left$k.pose.json" --slurpfile b "$tmp/right$k.pose.json" \
    '{timestamp: $a[0].timestamp, characters: {left: ($a[0] | del(.timestamp)), "1": ($b[0] | del(.timestamp))}}' \
    >> "$tmp/stream.jsonl"
done
mv "$tmp/stream.jsonl" "$out"
echo "wrote $out"
