#!/usr/bin/env bash
# `focusdepth depth --calibration CAL.yaml`: the file's optics replace the sweep's for every method (the depth map
# changes with them: a test that fails if the option is ignored) and the model fits its focus_response; a bad
# file is one message naming the file and the key, exit 2, no output; the sweep's focus breathing survives it.
# `focusdepth calibrate` on breathing targets corrects them and measures the breathing law.
source "$(dirname "$0")/cli_lib.sh"
cli_init "$@"

cli_write_two_plane_scene "$T/scene.yaml"
"$FD" render "$T/scene.yaml" -o "$T/sweep" --plan uniform_diopters --frames 8 >/dev/null
response() {  # FIRST_LEVEL WINDOW LEVEL2_WEIGHT: one focus_response entry
  cat <<Y
  - focus: {levels: 2, first_level: $1, window: $2, wavelet: db3, level2_weight: $3}
    sigma_px: [0, 0.5, 1, 2, 4, 8, 16]
    response: [1, 0.98, 0.9, 0.6, 0.3, 0.05, 0]
    uncertainty: [0, 0.01, 0.01, 0.01, 0.01, 0.01, 0]
Y
}
{ echo "optics: {lens_separation_mm: 110.6}"; echo "focus_response:"; response 1 24 16; response 3 32 0.25; } \
  >"$T/cal.yaml"

for m in model heisenberg; do
  "$FD" depth "$T/sweep/sweep.yaml" --method $m -o "$T/${m}_plain" >/dev/null || cli_fail "$m without calibration"
  "$FD" depth "$T/sweep/sweep.yaml" --method $m --calibration "$T/cal.yaml" -o "$T/${m}_cal" >"$T/${m}_cal.out" \
    || cli_fail "$m with --calibration failed"
  cmp -s "$T/${m}_plain/depth.tiff" "$T/${m}_cal/depth.tiff" \
    && cli_fail "$m: --calibration's optics did not change the depth map"
  cli_log "ok: $m depth changes with the calibrated optics"
done
grep -q "model (measured)" "$T/model_cal.out" || cli_fail "the model did not fit the measured response: $(cat "$T/model_cal.out")"

{ echo "optics: {lens_separation_mm: 110.6}"; echo "focus_response:"; response 1 24 16 | sed 's/0.6, 0.3/0.3, 0.6/'; } \
  >"$T/rising.yaml"
expect_input_error rising_response rising.yaml focus_response response -- \
  "$FD" depth "$T/sweep/sweep.yaml" --method model --calibration "$T/rising.yaml"
{ echo "optics: {lens_separation_mm: 110.6}"; echo "focus_response:"; response 4 64 0.25; } >"$T/other_level.yaml"
expect_input_error no_response_for_measure other_level.yaml focus_response -- \
  "$FD" depth "$T/sweep/sweep.yaml" --method model --calibration "$T/other_level.yaml"
echo "optics: {lens_separation_mm: -1}" >"$T/bad_optics.yaml"
expect_input_error bad_optics bad_optics.yaml lens_separation_mm -- \
  "$FD" depth "$T/sweep/sweep.yaml" --calibration "$T/bad_optics.yaml"
expect_input_error missing_file nowhere.yaml -- "$FD" depth "$T/sweep/sweep.yaml" --calibration "$T/nowhere.yaml"

# Focus breathing is the camera's the sweep was taken with: a file that says nothing of it keeps the sweep's (the
# depth is then corrected to the first frame's geometry, and differs from reading the same frames as still ones);
# a file that says otherwise than the sweep is one message naming both.
cli_write_two_plane_scene "$T/breathing_scene.yaml"
echo "breathing: on" >>"$T/breathing_scene.yaml"
"$FD" render "$T/breathing_scene.yaml" -o "$T/breathing" --plan uniform_diopters --frames 8 >/dev/null
grep -q "breathing: on" "$T/breathing/sweep.yaml" || cli_fail "the breathing sweep's manifest does not say so"
grep -v "breathing: on" "$T/breathing/sweep.yaml" >"$T/breathing/still.yaml"
echo "optics: {lens_separation_mm: 110.6}" >"$T/silent.yaml"
for s in sweep still; do
  "$FD" depth "$T/breathing/$s.yaml" --method gauss --calibration "$T/silent.yaml" -o "$T/breathing_$s" >/dev/null \
    || cli_fail "gauss on the $s manifest with --calibration failed"
done
grep -q "geometry: first_frame" "$T/breathing_sweep/depth.yaml" \
  || cli_fail "--calibration dropped the sweep's breathing: $(grep geometry "$T/breathing_sweep/depth.yaml")"
cmp -s "$T/breathing_sweep/depth.tiff" "$T/breathing_still/depth.tiff" \
  && cli_fail "the breathing correction did not change the depth map"
cli_log "ok: --calibration keeps the sweep's breathing"
echo "optics: {lens_separation_mm: 110.6, breathing: off}" >"$T/still_cal.yaml"
expect_input_error breathing_contradicted still_cal.yaml breathing/sweep.yaml breathing -- \
  "$FD" depth "$T/breathing/sweep.yaml" --method gauss --calibration "$T/still_cal.yaml"
echo "optics: {lens_separation_mm: 110.6, breathing: on}" >"$T/breathing_cal.yaml"
expect_input_error breathing_claimed breathing_cal.yaml sweep/sweep.yaml breathing -- \
  "$FD" depth "$T/sweep/sweep.yaml" --method gauss --calibration "$T/breathing_cal.yaml"

# calibrate on breathing target sweeps (optics B). --measure-breathing on a render with the axis 30 px left of and
# 15 px below the image centre gives back that axis and the stop distance and writes them into optics:. With the
# axis at the image centre, the focus response measured on the corrected breathing targets is the one of still
# targets of the same optics; uncorrected, it is not. (Off the centre the comparison does not hold: the level-1
# response of a checkerboard depends on where its edges fall on the pixel grid, which resampling a frame by a
# fraction of a pixel changes by up to 0.07 — docs/calibration_breathing.md.)
B='focal_length_mm: 25.2, sensor_distance_mm: 49, lens_separation_mm: 100, aperture_radius_mm: 2.5, pixel_pitch_um: 4.8, blur_floor_px: 0.6'
echo "optics: {$B}" >"$T/b.yaml"
echo "optics: {$B, breathing: on}" >"$T/b_breathing.yaml"
echo "optics: {$B, breathing: on, optical_center_px: [289.5, 254.5]}" >"$T/b_off_centre.yaml"
calibrate() {  # NAME TRUE_OPTICS ARGS...: the near targets, whose many cells off the axis breathe the most
  local name=$1 truth=$2; shift 2
  "$FD" calibrate -o "$T/cal_$name.yaml" --psf pillbox_gaussian --true-optics "$T/$truth" --initial "$T/b.yaml" \
    --distances 0.8,1,1.25 --response-levels 1 "$@" >"$T/cal_$name.out" 2>&1 \
    || { cli_fail "calibrate $name: $(cat "$T/cal_$name.out")"; return 0; }
}
calibrate still b.yaml
calibrate off_centre b_off_centre.yaml --measure-breathing --response-levels 0 --distances 1,1.5,2.5
calibrate measured b_breathing.yaml --measure-breathing
calibrate uncorrected b_breathing.yaml
grep breathing "$T/cal_off_centre.out" >&2 || cli_fail "calibrate --measure-breathing printed no breathing line"
# Stated tolerances: the axis within 3 px, the stop within 2 mm (2 %); the response within 0.1 of the still
# targets' at every blur node (measured 0.06), where the uncorrected one is more than 0.2 off somewhere (0.33).
"$PY" - "$T" <<'PY' || cli_fail "breathing calibration: see above"
import sys, yaml
t = sys.argv[1]
load = lambda n: yaml.safe_load(open(f"{t}/cal_{n}.yaml"))
still, off, measured, uncorrected = load("still"), load("off_centre"), load("measured"), load("uncorrected")
ok = True
for name, f, (x, y) in (("off_centre", off, (289.5, 254.5)), ("measured", measured, (319.5, 239.5))):
    o = f["optics"]
    cx, cy = o.get("optical_center_px", [0, 0])
    stop = o.get("stop_distance_mm", 0)
    print(f"{name}: breathing {o.get('breathing')}, centre {cx:.2f},{cy:.2f} (true {x},{y}), stop {stop:.2f} mm "
          "(true 100)", file=sys.stderr)
    ok &= o.get("breathing") is True and abs(cx - x) <= 3 and abs(cy - y) <= 3 and abs(stop - 100) <= 2
ok &= "stop_distance_mm" not in uncorrected["optics"] and "breathing" not in still["optics"]
def gap(a):
    r, s = a["focus_response"][0], still["focus_response"][0]
    assert r["sigma_px"] == s["sigma_px"], "different blur nodes"
    return max(abs(x - y) for x, y in zip(r["response"], s["response"]))
g_corrected, g_uncorrected = gap(measured), gap(uncorrected)
print(f"response vs still targets: corrected max |diff| {g_corrected:.3f}, uncorrected {g_uncorrected:.3f}",
      file=sys.stderr)
ok &= g_corrected < 0.1 and g_uncorrected > 0.2
sys.exit(0 if ok else 1)
PY
cli_log "ok: calibrate on breathing targets"
expect_cal_error() {  # NAME SUBSTRING ARGS...: exit 2, the message, no output file
  local name=$1 want=$2 rc=0; shift 2
  "$FD" calibrate -o "$T/bad_$name.yaml" "$@" >/dev/null 2>"$T/bad_$name.err" || rc=$?
  ((rc == 2)) || cli_fail "$name: exit $rc, expected 2"
  grep -q -- "$want" "$T/bad_$name.err" || cli_fail "$name: message without '$want': $(cat "$T/bad_$name.err")"
  [[ ! -e "$T/bad_$name.yaml" ]] || cli_fail "$name: wrote an output file"
}
# Still targets have no breathing to measure: one message, no file.
expect_cal_error still_measured "do not breathe" --true-optics "$T/b.yaml" --initial "$T/b.yaml" --distances 1,2 \
  --response-levels 0 --measure-breathing
expect_cal_error bad_breathing "--breathing" --breathing maybe

[[ $FAILS -eq 0 ]] || { cli_log "$FAILS check(s) failed"; exit 1; }
cli_log "all --calibration checks passed"
