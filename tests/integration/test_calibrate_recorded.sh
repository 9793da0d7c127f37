#!/usr/bin/env bash
# `focusdepth calibrate --recorded`: checkerboard sweeps on disk (rendered here through optics 0.5 mm off the
# defaults in D2), calibrated from the default optics, give back the optics they were taken with; bad input is a
# clear message and exit 2, with no output file; breathing recordings give back the camera's axis and stop distance.
source "$(dirname "$0")/lib.sh"
fd_init "$@"
CLI=$FD_BUILD/tools/focusdepth/focusdepth
TRUE_OPTICS='optics: {focal_length_mm: 25.2, sensor_distance_mm: 49.0, lens_separation_mm: 110.5, aperture_radius_mm: 2.9, pixel_pitch_um: 4.8, blur_floor_px: 0.8}'

# render_board SCENE OUT OPTICS DISTANCE RENDER_ARGS...: the checkerboard scene's board moved to DISTANCE m, seen
# through OPTICS (an optics: line), written to SCENE and rendered into OUT.
render_board() {
  local scene=$1 out=$2 optics=$3 d=$4; shift 4
  sed -E "/^  - name: board/,/distance_m/ s/(distance_m:) [0-9.]+/\1 $d/" "$FD_SOURCE/deploy/scenes/checkerboard.yaml" \
    >"$scene"
  echo "$optics" >>"$scene"
  grep -q "distance_m: $d" "$scene" || fd_fail "scene for $d m not made"
  "$CLI" render "$scene" -o "$out" "$@" >/dev/null || fd_fail "render of $scene failed"
}

recorded=()
for d in 0.8 1.5 3.0; do
  render_board "$FD_TMP/board_$d.yaml" "$FD_TMP/rail_$d" "$TRUE_OPTICS" "$d" --plan depth_of_field --seed 3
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

# Breathing recordings (optics B, the camera's axis at 289.5,254.5, which the recordings' manifests do not say):
# --measure-breathing gives back the axis within 3 px and the stop distance (D2 here) within 4 mm (measured 97.96
# +- 2.14), and writes them with breathing: on into the file.
B_BREATHING='optics: {focal_length_mm: 25.2, sensor_distance_mm: 49, lens_separation_mm: 100, aperture_radius_mm: 2.5, pixel_pitch_um: 4.8, blur_floor_px: 0.6, breathing: on, optical_center_px: [289.5, 254.5]}'
breathing=()
for d in 1.5 2.0 2.5; do
  render_board "$FD_TMP/breathing_$d.yaml" "$FD_TMP/breathing_rail_$d" "$B_BREATHING" "$d" \
    --plan uniform_diopters --frames 80 --seed 3
  grep -q "optical_center_px" "$FD_TMP/breathing_rail_$d/sweep.yaml" || fd_fail "the render did not record its axis"
  sed -i '/optical_center_px/d' "$FD_TMP/breathing_rail_$d/sweep.yaml"
  breathing+=("$d=$FD_TMP/breathing_rail_$d/sweep.yaml")
done
blist=$(IFS=,; echo "${breathing[*]}")
# The board is centred on the axis: 205,170 170x170 is on it at every distance (183 px wide at 2.5 m); a smaller
# rectangle gives the registration less lever (120 px: the stop 55-63 mm).
"$CLI" calibrate --recorded "$blist" --roi 205,170,170,170 --measure-breathing --response-levels 0 \
  --initial <(echo "${B_BREATHING/, optical_center_px: \[289.5, 254.5\]/}") \
  -o "$FD_TMP/breathing.yaml" >"$FD_TMP/breathing.out" 2>"$FD_TMP/breathing.err" \
  || { cat "$FD_TMP/breathing.err" >&2; fd_fail "calibrate --recorded --measure-breathing failed"; }
grep breathing "$FD_TMP/breathing.out" >&2 || fd_fail "no breathing line printed"
grep -q "breathing: on" "$FD_TMP/breathing.yaml" || fd_fail "the file does not say breathing: on"
read -r cx cy < <(sed -nE 's/^ *optical_center_px: *\[([-0-9.e]+), *([-0-9.e]+)\].*/\1 \2/p' "$FD_TMP/breathing.yaml")
stop=$(sed -nE 's/^ *stop_distance_mm: *([0-9.e]+).*/\1/p' "$FD_TMP/breathing.yaml")
[[ -n ${cx:-} && -n ${stop:-} ]] || fd_fail "no optical_center_px or stop_distance_mm in the written optics"
awk -v x="$cx" -v y="$cy" -v s="$stop" 'BEGIN { exit !(x > 286.5 && x < 292.5 && y > 251.5 && y < 257.5 && s > 96 && s < 104) }' \
  || fd_fail "measured axis $cx,$cy px, stop $stop mm; expected 289.5,254.5 +- 3 and 100 +- 4"
fd_log "measured axis $cx,$cy px (true 289.5,254.5), stop $stop mm (true 100)"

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
