#!/usr/bin/env bash
# `focusdepth depth SWEEP.yaml -o DIR --probe X,Y` on a rendered sweep of a noise-textured patch at 1.5 m before a
# flat grey wall: a pixel on the patch is accepted near 1.5 m, one on the flat wall is rejected, and the printed
# reason is the rule that rejected it (auto's tests, a fixed or variable σ² bound, the model's fit tests); each run
# writes DIR/probe_X_Y.png (decodes, 900×520, the curve drawn). A pixel outside the frame or a malformed --probe is
# one message, exit 2, no output folder.
source "$(dirname "$0")/cli_lib.sh"
cli_init "$@"

cat > "$T/scene.yaml" <<'YAML'
layers:
  - {name: wall, distance_m: 3.0, size_m: [2.0, 2.0], texture: {flat: {value: 0.5}}}
  - {name: patch, distance_m: 1.5, size_m: [0.25, 0.25], center_m: [-0.15, 0.0], texture: {noise: {scale_px: 2, seed: 4}}}
image: {width: 160, height: 120}
camera: {hfov_deg: 23.7}
noise: {full_well_e: 10000, read_noise_e: 6, exposure: 0.8}
seed: 5
YAML
"$FD" render "$T/scene.yaml" -o "$T/r" --plan uniform_diopters --frames 40 >/dev/null

# probe NAME X,Y [depth options...]: runs depth into $T/NAME, keeps the probe line in $T/NAME.line.
probe() {
  local name=$1 pixel=$2; shift 2
  "$FD" depth "$T/r/sweep.yaml" -o "$T/$name" --probe "$pixel" "$@" >"$T/$name.txt" 2>&1 ||
    { cli_fail "$name: depth --probe failed: $(cat "$T/$name.txt")"; return; }
  grep "^probe ($pixel)" "$T/$name.txt" >"$T/$name.line" || cli_fail "$name: no probe line: $(cat "$T/$name.txt")"
  cli_log "$name: $(cat "$T/$name.line")"
  local png="$T/$name/probe_${pixel/,/_}.png"
  "$PY" - "$png" <<'PY' || cli_fail "$name: $png"
import sys, cv2
img = cv2.imread(sys.argv[1])
if img is None or img.shape != (520, 900, 3): sys.exit(f'{sys.argv[1]}: {None if img is None else img.shape}')
b, g, r = [img[:, :, i].astype(int) for i in range(3)]
curve = ((b > 150) & (r < 60) & (g > 70) & (g < 130)).sum()  # the measured curve's blue, BGR (180, 100, 30)
if curve < 500: sys.exit(f'{sys.argv[1]}: only {curve} pixels of the curve drawn')
PY
}
want() {  # want NAME SUBSTRING: the probe line says it
  grep -qF -- "$2" "$T/$1.line" || cli_fail "$1: want '$2' in: $(cat "$T/$1.line")"
}

# Heisenberg with its default rejection (auto).
probe patch_auto 30,60 --method heisenberg
want patch_auto "heisenberg, accepted: depth 1.4"
probe wall_auto 140,60 --method heisenberg
want wall_auto "rejected: auto: peak/floor"
# A fixed and a variable bound name σ² and the bound.
probe wall_fixed 140,60 --method heisenberg --threshold fixed:0.05
want wall_fixed "rejected: sigma2"
want wall_fixed "> fixed bound 0.050"
probe wall_variable 140,60 --method heisenberg --threshold variable:0.01,0.02
want wall_variable "> variable bound"
# The model (this 40-frame sweep's default): the fitted curve on the patch, the fit's tests on the wall.
probe patch_model 30,60
want patch_model "model, accepted: depth 1.4"
probe wall_model 140,60
want wall_model "model, rejected: model fit"
probe patch_gauss 30,60 --method gauss
want patch_gauss "gauss, accepted"
# The verdict is the map's: the accepted pixel has a depth in depth.tiff, the rejected one NaN.
"$PY" - "$T" <<'PY' || cli_fail "probe verdicts disagree with depth.tiff"
import sys, cv2, numpy as np
t = sys.argv[1]
ok = cv2.imread(f'{t}/patch_auto/depth.tiff', cv2.IMREAD_UNCHANGED)[60, 30]
bad = cv2.imread(f'{t}/wall_auto/depth.tiff', cv2.IMREAD_UNCHANGED)[60, 140]
sys.exit(0 if abs(ok - 1.5) < 0.05 and np.isnan(bad) else f'patch {ok}, wall {bad}')
PY

expect_input_error outside "--probe 500,60: outside the frame (160x120)" -- \
  "$FD" depth "$T/r/sweep.yaml" --probe 500,60
expect_input_error malformed "--probe '12'" "expected X,Y" -- "$FD" depth "$T/r/sweep.yaml" --probe 12
grep -q -- "--probe X,Y" <<<"$("$FD" depth --help)" || cli_fail "depth --help does not list --probe"

[[ $FAILS -eq 0 ]] || { cli_log "$FAILS check(s) failed"; exit 1; }
cli_log "depth --probe: accepted and rejected pixels explained, plots written"
