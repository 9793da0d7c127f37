#!/usr/bin/env bash
# A camera whose buffers disagree with its configuration: fake_camera sends one frame in four 16 px narrower than
# the region camera_probe (acquisition's driver, AravisCamera) asked for. Those buffers must be counted as malformed
# and skipped, never passed on as frames, and go back to the stream's pool: with 4 stream buffers, 30 good frames
# take ~10 malformed ones, so a driver that kept them would starve after 4.
source "$(dirname "$0")/lib.sh"
fd_init "$@"
bin=$FD_BUILD/tools/fake_camera
scene=$FD_SOURCE/deploy/scenes/three_objects.yaml
[[ -x $bin/fake_camera && -x $bin/camera_probe ]] || fd_fail "fake_camera/camera_probe not built in $FD_BUILD"

fd_start fake_camera "$bin/fake_camera" --scene "$scene" --no-dds --focus-m 2 --fixed-seed 5 --malformed-every 3
fd_wait_line "$FD_TMP/fake_camera.out" '^ready 127\.0\.0\.1 640x480' 30 >/dev/null || fd_fail "fake_camera not ready"

cat >"$FD_TMP/probe.yaml" <<'Y'
camera: {device: 127.0.0.1, buffer_count: 4, trigger: free_run, frame_rate_hz: 40}
Y
"$bin/camera_probe" --config "$FD_TMP/probe.yaml" --frames 30 --timeout-ms 2000 >"$FD_TMP/probe.out" 2>&1 ||
  fd_fail "camera_probe did not get 30 frames: $(tail -5 "$FD_TMP/probe.out")"
grep '^counters' "$FD_TMP/probe.out" >&2
frames=$(grep -c '^frame [0-9]* id=.* size=640x480 bytes=307200 ' "$FD_TMP/probe.out")
((frames == 30)) || fd_fail "$frames of 30 frames were whole 640x480 frames: $(grep '^frame' "$FD_TMP/probe.out" | grep -v size=640x480 | head -3)"
malformed=$(sed -n 's/^counters .* malformed=\([0-9]*\).*/\1/p' "$FD_TMP/probe.out")
[[ -n $malformed ]] || fd_fail "no malformed counter in: $(grep '^counters' "$FD_TMP/probe.out")"
# 30 good frames after which one malformed in four: ~10; at least 6 whatever the timing (more than the 4 buffers).
((malformed >= 6)) || fd_fail "only $malformed malformed buffers counted (expected >= 6)"
grep -Eq '^counters .* incomplete=0 ' "$FD_TMP/probe.out" || fd_fail "malformed buffers counted as incomplete"
# They arrived: not frame-id gaps (dropped counts frames the camera sent that never came; loopback loses none).
grep -Eq '^counters .* dropped=0 ' "$FD_TMP/probe.out" || fd_fail "malformed buffers counted as dropped"

fd_stop fake_camera || fd_fail "fake_camera did not exit cleanly on SIGTERM (status $?)"
sent=$(sed -n 's/.*, \([0-9]*\) sent malformed.*/\1/p' "$FD_TMP/fake_camera.err")
[[ -n $sent ]] || fd_fail "fake_camera did not report what it sent malformed: $(cat "$FD_TMP/fake_camera.err")"
# Every malformed buffer the probe received is one the camera sent (none invented, e.g. from good frames).
((malformed <= sent)) || fd_fail "probe counted $malformed malformed, camera sent only $sent"
fd_log "PASS: 30 whole frames, $malformed malformed buffers skipped (camera sent $sent) through 4 stream buffers"
