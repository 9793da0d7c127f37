#!/usr/bin/env bash
# `focusdepth depth --calibration CAL.yaml`: the file's optics replace the sweep's for every method (the depth map
# changes with them: a test that fails if the option is ignored) and the model fits its focus_response; a bad
# file is one message naming the file and the key, exit 2, no output; the sweep's focus breathing survives it.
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

[[ $FAILS -eq 0 ]] || { cli_log "$FAILS check(s) failed"; exit 1; }
cli_log "all --calibration checks passed"
