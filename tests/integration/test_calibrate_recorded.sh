#!/usr/bin/env bash
# `focusdepth calibrate --recorded`: checkerboard sweeps on disk (rendered here through optics 0.5 mm off the
# defaults in D2), calibrated from the default optics, give back the optics they were taken with; bad input is a
# clear message and exit 2, with no output file.
source "$(dirname "$0")/lib.sh"
fd_init "$@"
CLI=$FD_BUILD/tools/focusdepth/focusdepth
TRUE_OPTICS='optics: {focal_length_mm: 25.2, sensor_distance_mm: 49.0, lens_separation_mm: 110.5, aperture_radius_mm: 2.9, pixel_pitch_um: 4.8, blur_floor_px: 0.8}'

recorded=()
for d in 0.8 1.5 3.0; do
  sed -E "/^  - name: board/,/distance_m/ s/(distance_m:) [0-9.]+/\1 $d/" "$FD_SOURCE/deploy/scenes/checkerboard.yaml" \
    >"$FD_TMP/board_$d.yaml"
  echo "$TRUE_OPTICS" >>"$FD_TMP/board_$d.yaml"
  grep -q "distance_m: $d" "$FD_TMP/board_$d.yaml" || fd_fail "scene for $d m not made"
  "$CLI" render "$FD_TMP/board_$d.yaml" -o "$FD_TMP/rail_$d" --plan depth_of_field --seed 3 >/dev/null \
    || fd_fail "render at $d m failed"
  recorded+=("$d=$FD_TMP/rail_$d/sweep.yaml")
done
list=$(IFS=,; echo "${recorded[*]}")
# The centre 100×100 px is on the 30 cm board at every distance (152 px wide at 3 m).
"$CLI" calibrate --recorded "$list" --roi 270,190,100,100 -o "$FD_TMP/optics.yaml" >"$FD_TMP/calibrate.out" \
  2>"$FD_TMP/calibrate.err" || { cat "$FD_TMP/calibrate.err" >&2; fd_fail "calibrate --recorded failed"; }
cat "$FD_TMP/calibrate.out" >&2
d2=$(sed -nE 's/^ *lens_separation_mm: *([0-9.]+).*/\1/p' "$FD_TMP/optics.yaml")
[[ -n $d2 ]] || fd_fail "no lens_separation_mm in the written optics"
awk -v d="$d2" 'BEGIN { exit !(d > 110.45 && d < 110.55) }' || fd_fail "D2 $d2 mm, expected 110.5 +- 0.05"
fd_log "recovered D2 = $d2 mm (true 110.5, started from 110.0)"

expect_usage_error() {  # NAME ARGS...: exit 2, a message on stderr, no output file
  local name=$1; shift
  local rc=0
  "$CLI" calibrate "$@" -o "$FD_TMP/bad_$name.yaml" >/dev/null 2>"$FD_TMP/bad_$name.err" || rc=$?
  ((rc == 2)) || fd_fail "$name: exit $rc, expected 2"
  [[ -s "$FD_TMP/bad_$name.err" ]] || fd_fail "$name: no message"
  [[ ! -e "$FD_TMP/bad_$name.yaml" ]] || fd_fail "$name: wrote an output file"
  fd_log "$name: $(head -n 1 "$FD_TMP/bad_$name.err")"
}
expect_usage_error one_distance --recorded "${recorded[0]}"
expect_usage_error roi_outside --recorded "$list" --roi 600,400,100,100
expect_usage_error missing_file --recorded "0.8=$FD_TMP/nowhere/sweep.yaml,1.5=$FD_TMP/rail_1.5/sweep.yaml"
expect_usage_error with_scene --recorded "$list" --scene "$FD_SOURCE/deploy/scenes/checkerboard.yaml"
fd_log "PASS"
