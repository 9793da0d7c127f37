#!/usr/bin/env bash
# Asking for the focus-curve model (thesis 3.3) on a sweep it cannot fit: fewer frames than its 4 parameters + 1,
# no focus distances, no optics block. Each is one message saying what is missing, exit 2, no output; the same
# sweeps with --method heisenberg still give a map, so the refusal is the model's, not the input's.
source "$(dirname "$0")/cli_lib.sh"
cli_init "$@"

cli_write_two_plane_scene "$T/scene.yaml"
"$FD" render "$T/scene.yaml" -o "$T/four" --plan uniform_diopters --frames 4 >/dev/null
"$FD" render "$T/scene.yaml" -o "$T/good" --plan uniform_diopters --frames 8 >/dev/null
grep -q '^optics:' "$T/good/sweep.yaml" || { cli_log "FAIL: the rendered sweep has no optics block"; exit 1; }

# strip FILE WHAT: a copy of the good sweep without its focus distances (what=distances) or its optics block.
strip() {
  local d="$T/$2"; rm -rf "$d"; cp -r "$T/good" "$d"
  "$PY" - "$d/sweep.yaml" "$2" <<'PY'
import re, sys
p, what = sys.argv[1], sys.argv[2]
s = open(p).read()
if what == "no_distances":
    s = re.sub(r", focus_distance_m: [0-9.eE+-]+", "", s)
else:
    s = s[:s.index("optics:")]
open(p, "w").write(s)
PY
  echo "$d/sweep.yaml"
}

expect_input_error too_few_for_model "at least 5 frames" "has 4" -- "$FD" depth "$T/four/sweep.yaml" --method model
y=$(strip good no_distances)
expect_input_error model_without_distances "focus distance" -- "$FD" depth "$y" --method model
expect_input_error gauss_without_distances "focus distance" -- "$FD" depth "$y" --method gauss
"$FD" depth "$y" --method heisenberg -o "$T/h_nodist" >/dev/null 2>&1 || cli_fail "heisenberg on the same sweep failed"
y=$(strip good no_optics)
expect_input_error model_without_optics "optics" -- "$FD" depth "$y" --method model
"$FD" depth "$y" --method heisenberg -o "$T/h_noopt" >/dev/null 2>&1 || cli_fail "heisenberg on the same sweep failed"
[[ -f "$T/h_noopt/depth.tiff" ]] || cli_fail "no depth.tiff from heisenberg without optics"

[[ $FAILS -eq 0 ]] || { cli_log "$FAILS check(s) failed"; exit 1; }
cli_log "all model bad-input checks passed"
