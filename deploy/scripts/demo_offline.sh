#!/usr/bin/env bash
# Offline demo, no DDS: renders the thesis's three-object scene (objects at 1, 2 and 4 m before a far wall) as a
# 5 cm focal sweep into out/offline/sweep, estimates depth into out/offline/depth, and prints the summary.
#   deploy/scripts/demo_offline.sh BUILD_DIR
set -euo pipefail
[[ $# -ge 1 ]] || { echo "usage: $0 BUILD_DIR" >&2; exit 2; }
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
FD=$(cd "$1" && pwd)/tools/focusdepth/focusdepth
[[ -x "$FD" ]] || { echo "$0: $FD is not built (cmake --build $1 --target focusdepth)" >&2; exit 1; }
OUT=$ROOT/out/offline
rm -rf "$OUT/sweep" "$OUT/depth"
"$FD" render "$ROOT/deploy/scenes/three_objects.yaml" -o "$OUT/sweep"
"$FD" depth "$OUT/sweep/sweep.yaml" -o "$OUT/depth"
echo "depth map: $OUT/depth/depth.png (colour, scale bar in metres); depth.tiff holds the metres"
