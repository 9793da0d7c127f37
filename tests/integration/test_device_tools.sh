#!/usr/bin/env bash
# The device tools against simulators, in a loopback-only namespace:
#   focusdepth lens   against tools/lens_emulator (a pty) on firmware A and B: info, set + read-back, get, a
#                     stepped sweep with per-plane times; out of range → exit 2 (bad input), wrong firmware, a
#                     hung device, no device → exit 3 (device fault), each with one message naming the device;
#   focusdepth camera against Aravis' fake GigE Vision camera (arv-fake-gv-camera-0.8 -i 127.0.0.1): info, grab of
#                     software-triggered and free-running frames into frames + sweep.yaml that `focusdepth depth`
#                     reads; ROI offset + binning 2, open by serial:ARV01, hardware trigger on Line0 (and the
#                     fake's refusal of Line1 / FallingEdge: exit 2, what was asked of it); too few frames (exit 2)
#                     and an absent or silent camera (exit 3) → no output folder.
source "$(dirname "$0")/lib.sh"
fd_init "$@"

FD=$FD_BUILD/tools/focusdepth/focusdepth
EMULATOR=$FD_BUILD/tools/lens_emulator/lens_emulator
for b in "$FD" "$EMULATOR"; do [[ -x $b ]] || fd_fail "missing $b (build it first)"; done
command -v arv-fake-gv-camera-0.8 >/dev/null || fd_fail "arv-fake-gv-camera-0.8 (aravis-tools) missing"
"$FD" --help | grep -q '^  lens ' || fd_fail "focusdepth was built without the device tools"

# ---- lens ----
for firmware in A B; do
  fd_start "emu_$firmware" "$EMULATOR" --firmware "$firmware" --min-dpt 8.3 --max-dpt 20 --serial "EMU0000$firmware"
  dev=$(fd_wait_line "$FD_TMP/emu_$firmware.out" '^/dev/' 5) || fd_fail "emulator printed no device"

  "$FD" lens --device "$dev" info >"$FD_TMP/info_$firmware" || fd_fail "lens info failed"
  cat "$FD_TMP/info_$firmware" >&2
  grep -Eq "firmware +type $firmware, version 1\.9\.1\.0" "$FD_TMP/info_$firmware" || fd_fail "info: firmware"
  grep -Eq "serial +EMU0000$firmware" "$FD_TMP/info_$firmware" || fd_fail "info: serial"
  grep -Eq "temperature +30\.00 degC \(limits 20\.0\.\.60\.0 degC\)" "$FD_TMP/info_$firmware" || fd_fail "info: temperature"
  grep -Eq "mode +focal power" "$FD_TMP/info_$firmware" || fd_fail "info: mode"
  grep -Eq "focal power +8\.300\.\.20\.000 dpt \(status: ok\)" "$FD_TMP/info_$firmware" || fd_fail "info: range"

  out=$("$FD" lens --device "$dev" set 12.5) || fd_fail "lens set failed: $out"
  [[ $out == *"target   12.500 dpt  applied   12.500 dpt"* ]] || fd_fail "set: $out"
  out=$("$FD" lens --device "$dev" get) || fd_fail "lens get failed: $out"  # a new session: the lens kept it
  [[ $out == "focal power 12.500 dpt"* ]] || fd_fail "get: $out"

  "$FD" lens --device "$dev" sweep 8.5 19.5 5 >"$FD_TMP/sweep_$firmware" || fd_fail "lens sweep failed"
  cat "$FD_TMP/sweep_$firmware" >&2
  /usr/bin/python3 - "$FD_TMP/sweep_$firmware" <<'PY' || fd_fail "sweep: planes wrong"
import re, sys
rows = [re.match(r"plane (\d+)/5 +target +([\d.]+) dpt +applied +([\d.]+) dpt +settled in +([\d.]+) ms", l)
        for l in open(sys.argv[1]) if l.startswith("plane")]
assert len(rows) == 5 and all(rows), rows
want = [8.5, 11.25, 14.0, 16.75, 19.5]
for r, w in zip(rows, want):
    assert abs(float(r.group(2)) - w) < 1e-9 and abs(float(r.group(3)) - w) <= 0.005, r.group(0)
    assert float(r.group(4)) >= 5.0, r.group(0)  # never faster than the 5 ms settle wait
PY

  fd_expect_fail "range_$firmware" " ERROR focusdepth lens: lens serial $dev: focal power 25\.0+ dpt outside the lens's range" \
    "$FD" lens --device "$dev" set 25
  other=$([[ $firmware == A ]] && echo B || echo A)
  fd_expect_fault "firmware_$firmware" "lens serial $dev: firmware type $firmware, configured $other" \
    "$FD" lens --device "$dev" --firmware "$other" info
  kill -USR1 "$(fd_pid "emu_$firmware")"  # the device hangs
  sleep 0.2
  fd_expect_fault "hung_$firmware" "lens serial $dev: handshake 'Start' not answered" \
    "$FD" lens --device "$dev" --timeout-ms 30 get
  fd_stop "emu_$firmware" 5 || fd_fail "lens_emulator did not exit 0"
done
fd_expect_fault no_device "lens serial /nonexistent/ttyACM9: cannot open: No such file" \
  "$FD" lens --device /nonexistent/ttyACM9 info
fd_expect_fail bad_steps "sweep STEPS: '1' is not a whole number of planes" "$FD" lens --device auto sweep 9 10 1

# ---- camera ----
fd_start arv arv-fake-gv-camera-0.8 -i 127.0.0.1 -s ARV01
ok=
for _ in $(seq 50); do  # it prints nothing when ready: ask until it answers
  if "$FD" camera --id 127.0.0.1 info >"$FD_TMP/cam_info" 2>&1; then ok=1; break; fi
  sleep 0.2
done
[[ -n $ok ]] || fd_fail "Aravis' fake camera did not answer: $(cat "$FD_TMP/cam_info")"
cat "$FD_TMP/cam_info" >&2
grep -Eq "serial +ARV01" "$FD_TMP/cam_info" || fd_fail "camera info: serial"
grep -Eq "model +Fake" "$FD_TMP/cam_info" || fd_fail "camera info: model"
grep -Eq "formats .* Mono8\*" "$FD_TMP/cam_info" || fd_fail "camera info: offered formats"

"$FD" camera --id 127.0.0.1 --width 512 --height 256 --exposure-us 2000 grab 5 -o "$FD_TMP/grab8" \
  >"$FD_TMP/grab8.log" || fd_fail "grab (software trigger) failed: $(cat "$FD_TMP/grab8.log")"
"$FD" camera --id 127.0.0.1 --pixel-format MONO16 --trigger free_run --frame-rate 20 grab 3 -o "$FD_TMP/grab16" \
  >"$FD_TMP/grab16.log" || fd_fail "grab (free run, MONO16) failed: $(cat "$FD_TMP/grab16.log")"
cat "$FD_TMP/grab8.log" >&2
grep -Eq "^counters completed=5 failures=0 .* grabbed=5 timeouts=0 incomplete=0 dropped=0" "$FD_TMP/grab8.log" ||
  fd_fail "grab: counters"
/usr/bin/python3 - "$FD_TMP" <<'PY' || fd_fail "grabbed frames wrong"
import sys, cv2, re
tmp = sys.argv[1]
for d, n, shape, dtype in (("grab8", 5, (256, 512), "uint8"), ("grab16", 3, (480, 640), "uint16")):
    ids = [int(m.group(1)) for m in (re.match(r"frame \d+ id=(\d+)", l) for l in open(f"{tmp}/{d}.log")) if m]
    assert len(ids) == n and all((b - a) % 65535 == 1 for a, b in zip(ids, ids[1:])), ids
    text = open(f"{tmp}/{d}/sweep.yaml").read()
    for i in range(1, n + 1):
        assert f"{{file: frame_{i:03d}.png, index: {i}}}" in text, text
        img = cv2.imread(f"{tmp}/{d}/frame_{i:03d}.png", cv2.IMREAD_UNCHANGED)
        assert img is not None and img.shape == shape and str(img.dtype) == dtype, (d, i, None if img is None else img.shape)
        assert dtype != "uint8" or img.std() > 0, "flat frame"  # Aravis' fake draws its ramp in Mono8 only
PY
# The recorded folder is a sweep the offline tools take (no focus distances: depth in frame-index units).
"$FD" depth "$FD_TMP/grab8/sweep.yaml" -o "$FD_TMP/grab8_depth" >"$FD_TMP/depth.log" 2>&1 ||
  fd_fail "focusdepth depth on the grabbed sweep: $(cat "$FD_TMP/depth.log")"
[[ -f $FD_TMP/grab8_depth/depth.tiff ]] || fd_fail "no depth.tiff from the grabbed sweep"

fd_expect_fail few_frames "grab N: '2' is not a number of frames in 3\.\.100000" \
  "$FD" camera --id 127.0.0.1 grab 2 -o "$FD_TMP/few"
[[ ! -e $FD_TMP/few ]] || fd_fail "few_frames left an output folder"

# Region offset and binning (the fake has BinningHorizontal/Vertical 1..16 and a 2048x2048 sensor), read back by info.
roi=(--offset-x 100 --offset-y 50 --binning-x 2 --binning-y 2 --width 256 --height 128)
"$FD" camera --id 127.0.0.1 "${roi[@]}" info >"$FD_TMP/roi_info" 2>&1 || fd_fail "info with ROI: $(cat "$FD_TMP/roi_info")"
grep -Eq "region +256x128 at \(100,50\)" "$FD_TMP/roi_info" || fd_fail "info: ROI offset: $(cat "$FD_TMP/roi_info")"
grep -Eq "binning +2x2" "$FD_TMP/roi_info" || fd_fail "info: binning: $(cat "$FD_TMP/roi_info")"
grep -Eq "trigger +software \(source Software\)" "$FD_TMP/roi_info" || fd_fail "info: trigger source"
"$FD" camera --id 127.0.0.1 "${roi[@]}" grab 3 -o "$FD_TMP/grab_roi" >"$FD_TMP/grab_roi.log" 2>&1 ||
  fd_fail "grab with ROI and binning 2: $(cat "$FD_TMP/grab_roi.log")"
/usr/bin/python3 - "$FD_TMP/grab_roi" <<'PY' || fd_fail "ROI frames wrong"
import sys, cv2
for i in (1, 2, 3):
    img = cv2.imread(f"{sys.argv[1]}/frame_{i:03d}.png", cv2.IMREAD_UNCHANGED)
    assert img is not None and img.shape == (128, 256), None if img is None else img.shape
PY
fd_expect_fail roi_outside "region 600x480 at \(1500,0\) does not fit the sensor 2048x2048 \(1024x1024 at binning 2x2\)" \
  "$FD" camera --id 127.0.0.1 --binning-x 2 --binning-y 2 --offset-x 1500 --width 600 info
# Open by serial: discovery (broadcast; only loopback here) finds the fake's id; an unknown serial lists what was seen.
"$FD" camera --id serial:ARV01 info >"$FD_TMP/serial_info" 2>&1 || fd_fail "open by serial: $(cat "$FD_TMP/serial_info")"
grep -Eq "serial +ARV01" "$FD_TMP/serial_info" || fd_fail "open by serial: $(cat "$FD_TMP/serial_info")"
fd_expect_fault no_serial "no camera with serial NOPE found; discovery saw .*serial ARV01, 127\.0\.0\.1" \
  "$FD" camera --id serial:NOPE info
# Hardware trigger: the fake's TriggerSource offers Software and Line0 only, TriggerActivation RisingEdge only.
"$FD" camera --id 127.0.0.1 --trigger hardware --trigger-activation rising info >"$FD_TMP/hw_info" 2>&1 ||
  fd_fail "hardware trigger Line0: $(cat "$FD_TMP/hw_info")"
grep -Eq "trigger +hardware \(source Line0\) \(activation RisingEdge\)" "$FD_TMP/hw_info" ||
  fd_fail "info: hardware trigger: $(cat "$FD_TMP/hw_info")"
# No line fires on the fake: TriggerMode On took effect when no frame comes (a free-running camera would send some).
fd_expect_fault hw_no_edge "frame 1 of 3 did not come within 500 ms" \
  "$FD" camera --id 127.0.0.1 --trigger hardware --timeout-ms 500 grab 3 -o "$FD_TMP/hw_none"
fd_expect_fail hw_line1 "set TriggerSource Line1: .*'Line1' not an entry" \
  "$FD" camera --id 127.0.0.1 --trigger hardware --trigger-source Line1 info
fd_expect_fail hw_falling "set TriggerActivation FallingEdge" \
  "$FD" camera --id 127.0.0.1 --trigger hardware --trigger-activation falling info
fd_expect_fail source_without_hw "--trigger-source and --trigger-activation need --trigger hardware" \
  "$FD" camera --id 127.0.0.1 --trigger-source Line0 info
fd_stop arv || true  # Aravis' tool has no SIGTERM handler: 143 is its normal end
fd_expect_fault no_camera "camera 127\.0\.0\.1: " "$FD" camera --id 127.0.0.1 --timeout-ms 500 grab 3 -o "$FD_TMP/none"
[[ ! -e $FD_TMP/none ]] || fd_fail "an absent camera left an output folder"
fd_log "PASS"
