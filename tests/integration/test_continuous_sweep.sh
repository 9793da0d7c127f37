#!/usr/bin/env bash
# Continuous sweep end to end, against the stepped one, on the simulated devices: lens_emulator + lens_control,
# fake_camera (rendering each frame at the lens's power at its exposure time: the triangle's in continuous mode),
# production acquisition, two focus_measure workers, depth_fit, and `focusdepth depth-maps` saving the maps.
#   stepped:    15 depth-of-field planes, a software trigger per plane (the thesis's set / settle / trigger);
#   continuous: the lens's triangle over the same focal-power range, the camera free-running, one sweep per rising
#               ramp, each frame's power from its exposure stamp and the waveform's phase;
#   both:       the same with a sweep per ramp (the falling ones too), the simulated lens LENS_LAG_MS behind its
#               drive and acquisition's lag_ms as much (nolag: lag_ms 0, printed only: the depths shift, the rising ramps' one
#               way and the falling ramps' the other).
# Both must give complete depth maps where the three-object scene (1, 2, 4 m; the 12 m wall is beyond the 10 m far
# plane) is at its distance; the frames per second each reaches and the depth errors are printed.
# Unsecured: secured, it failed twice on the loaded 2-core machine (load 10-15), once with depth-maps not
# "listening" within the test's 10 s (a secured participant starts seconds slower there; README "DDS Security").
# Unsecured, 10 s ran out too at load 16-21 (four builds beside the suite): the wait is 60 s.
FD_SECURITY=off
source "$(dirname "$0")/lib.sh"
fd_init "$@"
CLI=$FD_BUILD/tools/focusdepth/focusdepth
for b in "$CLI" "$FD_BUILD/services/acquisition/acquisition" "$FD_BUILD/services/focus_measure/focus_measure" \
  "$FD_BUILD/services/depth_fit/depth_fit" "$FD_BUILD/tools/fake_camera/fake_camera" \
  "$FD_BUILD/tools/lens_emulator/lens_emulator" "$FD_BUILD/services/lens_control/lens_control"; do
  [[ -x $b ]] || fd_fail "missing $b (build it first)"
done
SWEEPS=3
# 20 frames a ramp at 20 Hz over a 2 s triangle (not 22 at 45 Hz over 1 s): the same sweeps for half the frames a
# second, so a busy machine's fake_camera still delivers them (at 45 Hz under load it gave 17.8 frames/s, sweeps of
# 5 frames and no depth). The simulated lens lag is 40 ms, the same shift in diopters as 20 ms was on the 1 s period.
PERIOD_MS=${FD_CONTINUOUS_PERIOD_MS:-2000}
RATE_HZ=${FD_CONTINUOUS_RATE_HZ:-20}
LENS_LAG_MS=$((20 * PERIOD_MS / 1000))

"$CLI" render "$FD_SOURCE/deploy/scenes/three_objects.yaml" -o "$FD_TMP/truth" --frames 3 >/dev/null ||
  fd_fail "render (ground truth) failed"

# deploy NAME MODE [RAMPS [LENS_LAG_MS [LAG_MS]]]: $FD_TMP/NAME.yaml, the single-host deployment with the
# three-object scene and this acquisition mode (continuous: ramps rising or both; the simulated lens's lag behind
# its triangle, and the lag acquisition assumes).
deploy() {
  local mode=$2 ramps=${3:-rising} lens_lag=${4:-0} lag=${5:-0} f=$FD_TMP/$1.yaml
  sed -e "s|profile_file: \.\./dds/local.xml|profile_file: $FD_SOURCE/deploy/dds/local.xml|" \
      -e "s|file: \.\./scenes/approaching_obstacle.yaml|file: $FD_SOURCE/deploy/scenes/three_objects.yaml|" \
      -e "s|^  mode: stepped .*|  mode: $mode|" -e "s|^  period_ms: .*|  period_ms: $PERIOD_MS|" \
      -e "s|^  sweeps: 0 .*|  sweeps: $SWEEPS|" -e "s|^  png_dir: .*|  png_dir: \"\"|" \
      -e "s|^  min_workers: 1 .*|  min_workers: 2|" -e "s|^  ramps: rising .*|  ramps: $ramps|" \
      -e "s|^  lens_lag_ms: 0 .*|  lens_lag_ms: $lens_lag|" -e "s|^  lag_ms: 0.0 .*|  lag_ms: $lag|" \
      "$FD_SOURCE/deploy/config/local.yaml" >"$f"
  if [[ $mode == continuous ]]; then
    sed -i -e "s|^  trigger: software .*|  trigger: free_run\n  frame_rate_hz: $RATE_HZ|" "$f"
  fi
  cat >>"$f" <<YAML
sweep:
  plan: depth_of_field
  near_m: 0.5
  far_m: 10.0
  subsample: 15
YAML
  grep -q "^  mode: $mode$" "$f" || fd_fail "deployment: no mode line"
}

# run NAME MODE [RAMPS]: the whole pipeline once; depth maps into $FD_TMP/NAME/.
run() {
  local mode=$1 cfg=$FD_TMP/$1.yaml
  deploy "$@"
  mkdir -p "$FD_TMP/$mode"
  fd_start "emu_$mode" "$FD_BUILD/tools/lens_emulator/lens_emulator" --settle-ms 1
  local pty
  pty=$(fd_wait_line "$FD_TMP/emu_$mode.out" '^/dev/' 10) || fd_fail "lens_emulator gave no device"
  fd_start "lens_$mode" "$FD_BUILD/services/lens_control/lens_control" --config "$cfg" --device "$pty"
  fd_wait_line "$FD_TMP/lens_$mode.err" 'lens_control: lens ' 15 >/dev/null || fd_fail "lens_control did not connect"
  fd_start "cam_$mode" "$FD_BUILD/tools/fake_camera/fake_camera" --config "$cfg"
  fd_wait_line "$FD_TMP/cam_$mode.out" '^ready 127\.0\.0\.1 640x480' 30 >/dev/null || fd_fail "fake_camera not ready"
  fd_start "fm0_$mode" "$FD_BUILD/services/focus_measure/focus_measure" --config "$cfg" --worker-id 0
  fd_start "fm1_$mode" "$FD_BUILD/services/focus_measure/focus_measure" --config "$cfg" --worker-id 1
  fd_start "df_$mode" "$FD_BUILD/services/depth_fit/depth_fit" --config "$cfg"
  fd_start "maps_$mode" "$CLI" depth-maps --config "$cfg" --save "$FD_TMP/$mode" --maps "$SWEEPS" --timeout 120
  fd_wait_line "$FD_TMP/maps_$mode.err" 'listening' 60 >/dev/null || fd_fail "depth-maps not listening"
  [[ -n ${FD_RECORD:-} ]] && fd_start "rec_$mode" "$CLI" record -o "$FD_TMP/rec_$mode" --config "$cfg" --sweeps "$SWEEPS" --timeout 120
  local status=0
  timeout 120 "$FD_BUILD/services/acquisition/acquisition" --config "$cfg" >"$FD_TMP/acq_$mode.out" \
    2>"$FD_TMP/acq_$mode.err" || status=$?
  cat "$FD_TMP/acq_$mode.out" >&2
  tail -n 3 "$FD_TMP/acq_$mode.err" >&2
  [[ $status -eq 0 ]] || fd_fail "$mode: acquisition exited $status"
  fd_wait_line "$FD_TMP/maps_$mode.out" "^map sweep=$SWEEPS " 30 >/dev/null || fd_fail "$mode: map of sweep $SWEEPS missing"
  cat "$FD_TMP/maps_$mode.out" >&2
  [[ -n ${FD_RECORD:-} ]] && { sleep 2; fd_stop "rec_$mode" 10 || true; }
  for p in "maps_$mode" "df_$mode" "fm0_$mode" "fm1_$mode" "cam_$mode" "lens_$mode" "emu_$mode"; do
    fd_stop "$p" 10 || true
  done
}

run stepped stepped
run continuous continuous rising
# Both ramps, with a lens 20 ms behind its drive: compensated by lag_ms (and, for the figures, not compensated).
run both continuous both "$LENS_LAG_MS" "$LENS_LAG_MS"
run nolag continuous both "$LENS_LAG_MS" 0
grep -Eq "lens_control: triangle [0-9.]+\.\.[0-9.]+ dpt, period $PERIOD_MS ms" "$FD_TMP/lens_continuous.err" ||
  fd_fail "lens_control did not start the triangle"
for name in continuous both; do
  [[ $(grep -Ec '^map sweep=[0-9]+ frames=([0-9]+)/\1 complete=1' "$FD_TMP/maps_$name.out") -ge $SWEEPS ]] ||
    fd_fail "$name: not $SWEEPS complete maps"
done
grep -Eq '^sweep [0-9]+: [0-9]+/[0-9]+ frames \(falling ramp' "$FD_TMP/acq_both.out" || fd_fail "both: no falling-ramp sweep"
[[ $(grep -Ec '^map sweep=[0-9]+ frames=15/15 complete=1' "$FD_TMP/maps_stepped.out") -ge $SWEEPS ]] ||
  fd_fail "stepped: not $SWEEPS complete maps"

/usr/bin/python3 - "$FD_TMP" "$SWEEPS" <<'PY' || fd_fail "depth maps wrong"
import re, sys, cv2, numpy as np
d, sweeps = sys.argv[1], int(sys.argv[2])
gt_full = cv2.imread(f"{d}/truth/gt_depth.tiff", cv2.IMREAD_UNCHANGED)
# Frames per second: stepped from its sweep lines (frames / seconds of the sweeps), continuous from the camera's
# stamps (acquisition's summary) and the frames that went into sweeps over the same run.
stepped = [re.match(r"sweep \d+: (\d+)/\d+ frames in ([\d.]+) s", l) for l in open(f"{d}/acq_stepped.out")]
stepped = [m for m in stepped if m]
fps_stepped = sum(int(m.group(1)) for m in stepped) / sum(float(m.group(2)) for m in stepped)
print(f"FPS stepped: {fps_stepped:.1f} frames/s into sweeps, "
      f"{len(stepped) / sum(float(s.group(2)) for s in stepped):.2f} sweeps/s ({len(stepped)} sweeps of 15 planes)",
      file=sys.stderr)
for name in ("continuous", "both"):
    summary = [l for l in open(f"{d}/acq_{name}.err") if "acquisition: continuous:" in l][-1]
    m = re.search(r"camera (\d+) frames, \d+ timeouts, ([\d.]+) fps;", summary)
    cont = [re.match(r"sweep \d+: (\d+)/(\d+) frames \((rising|falling) ramp -?\d+, ([\d.]+)\.\.([\d.]+) dpt\) "
                     r"in ([\d.]+) s", l) for l in open(f"{d}/acq_{name}.out")]
    cont = [c for c in cont if c]
    assert len(cont) == sweeps, cont
    used = sum(int(c.group(1)) for c in cont[1:])
    span = sum(float(c.group(6)) for c in cont[1:])  # sweep-to-sweep times after the first
    print(f"FPS {name} ({'rising ramps' if name == 'continuous' else 'both ramps'}): camera "
          f"{float(m.group(2)):.1f} frames/s, {int(cont[1].group(1))} frames a sweep, {used / span:.1f} frames/s "
          f"into sweeps, {len(cont[1:]) / span:.2f} sweeps/s", file=sys.stderr)
# Per mode: every sweep's map has depth in at least 2 % of its cells within the sweep's range, 60 % of them within
# 10 % of the truth, and the median (over the sweeps) of the median relative error is under 5 %. A continuous
# sweep's frames fall at whatever phase the free-running camera gives them against the objects' depths: with ~0.08
# dpt between frames, a run whose frames straddle an object's focus keeps fewer of its cells (seen: 4 % to 20 % of
# the map from run to run, about the same in every sweep of a run; rising and falling ramps differ in "both").
ok_all = True
summary_error = {}
for mode in ("stepped", "continuous", "both", "nolag"):
    medians = []
    for s in range(1, sweeps + 1):
        dm = cv2.imread(f"{d}/{mode}/depth_{s}.tiff", cv2.IMREAD_UNCHANGED)
        assert dm is not None, f"{mode}: no map {s}"
        gt = cv2.resize(gt_full, (dm.shape[1], dm.shape[0]), interpolation=cv2.INTER_NEAREST)
        ok = np.isfinite(dm) & (gt <= 10.0)
        rel = np.abs(dm[ok] - gt[ok]) / gt[ok]
        per_object = []
        for z in (1.0, 2.0, 4.0):
            sel = ok & np.isclose(gt, z)
            per_object.append(f"{z:.0f} m: {np.median(dm[sel]):.3f} m" if sel.sum() else f"{z:.0f} m: none")
        good = ok.sum() > 0.02 * dm.size and np.mean(rel < 0.10) > 0.6
        if mode != "nolag":
            ok_all &= bool(good)
        # A sweep with no cell in range has no error to take a median of: it counts as wholly wrong (1.0), not NaN.
        # Under load the free-running camera gives fewer frames a sweep, and the uncompensated lag (nolag) then had a
        # sweep of 11 frames with no depth in range: its NaN failed "nolag worse than both", which it showed.
        medians.append(float(np.median(rel)) if rel.size else 1.0)
        print(f"DEPTH {mode} sweep {s}: {ok.sum()} of {dm.size} cells with depth in range, median relative error "
              f"{medians[-1]:.3f}, within 10 % {np.mean(rel < 0.10) if rel.size else 0:.2f}; median depth "
              f"{', '.join(per_object)}"
              f"{'' if good else '  <-- BAD'}", file=sys.stderr)
    print(f"DEPTH {mode}: median of the sweeps' median relative errors {np.median(medians):.3f}", file=sys.stderr)
    summary_error[mode] = float(np.median(medians))
    if mode != "nolag":
        ok_all &= bool(np.median(medians) < 0.05)
# The lag is real: not compensated, the same lens gives clearly worse depth.
ok_all &= summary_error["nolag"] > 2 * summary_error["both"]
sys.exit(0 if ok_all else 1)
PY
fd_log "PASS"
