#!/usr/bin/env bash
# `focusdepth depth` end to end, ms a frame: the median of REPS runs of each binary given, interleaved (A B A B …)
# so that a loaded machine weighs on both alike. One line per binary a script can read:
#   RESULT binary=PATH frames=N runs=R ms_per_frame_median=X user_ms_per_frame_median=U load=L
# ms_per_frame is the wall time of the whole command (manifest, decode, measure, fit, outputs) over the frames.
#   tests/bench/cli/run_depth_speed.sh [--sweep SWEEP.yaml] [--reps 5] [--args "--method heisenberg"] FOCUSDEPTH...
# Without --sweep it renders the three-object scene's 191-frame VGA sweep (5 cm steps) into a temporary folder.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
sweep="" reps=5 extra=""
while [[ $# -gt 0 ]]; do
  case $1 in
    --sweep) sweep=$2; shift 2 ;;
    --reps) reps=$2; shift 2 ;;
    --args) extra=$2; shift 2 ;;
    *) break ;;
  esac
done
[[ $# -ge 1 ]] || { echo "usage: $0 [--sweep SWEEP.yaml] [--reps N] [--args ARGS] FOCUSDEPTH..." >&2; exit 2; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
if [[ -z $sweep ]]; then
  "$1" render "$here/../../../deploy/scenes/three_objects.yaml" -o "$tmp/sweep" >/dev/null
  sweep=$tmp/sweep/sweep.yaml
fi
frames=$(grep -c "file:" "$sweep")
declare -A wall user
for ((r = 0; r < reps; ++r)); do
  for bin in "$@"; do
    rm -rf "$tmp/out"
    # shellcheck disable=SC2086  # extra is a list of options
    /usr/bin/time -f "%e %U %S" -o "$tmp/time" "$bin" depth "$sweep" -o "$tmp/out" $extra >/dev/null
    read -r e u s < "$tmp/time"
    wall[$bin]+="$(awk -v e="$e" -v n="$frames" 'BEGIN { printf "%.3f", 1000 * e / n }') "
    user[$bin]+="$(awk -v u="$u" -v s="$s" -v n="$frames" 'BEGIN { printf "%.3f", 1000 * (u + s) / n }') "
  done
done
median() { tr ' ' '\n' | grep . | sort -g | awk '{ v[NR] = $1 } END { print (NR % 2 ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2) }'; }
load=$(cut -d' ' -f1 /proc/loadavg)
for bin in "$@"; do
  echo "RESULT binary=$bin frames=$frames runs=$reps ms_per_frame_median=$(echo "${wall[$bin]}" | median)" \
       "user_ms_per_frame_median=$(echo "${user[$bin]}" | median) load=$load"
done
