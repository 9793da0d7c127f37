#!/usr/bin/env bash
# fake_camera serves the three-object scene focused at 2 m on 127.0.0.1; camera_probe grabs software-triggered
# frames through AravisCamera (acquisition's driver) over GigE Vision. The frames must be, pixel for pixel, the
# simulator's rendering of that scene at that focus (same noise seed), and differ from its rendering at 4 m; in
# Mono16 the same pixels scaled to 16 bits (×257); a pixel format the camera lacks is refused by name.
source "$(dirname "$0")/lib.sh"
fd_init "$@"
bin=$FD_BUILD/tools/fake_camera
scene=$FD_SOURCE/deploy/scenes/three_objects.yaml
[[ -x $bin/fake_camera && -x $bin/camera_probe ]] || fd_fail "fake_camera/camera_probe not built in $FD_BUILD"

fd_start fake_camera "$bin/fake_camera" --scene "$scene" --no-dds --focus-m 2 --fixed-seed 5
fd_wait_line "$FD_TMP/fake_camera.out" '^ready 127\.0\.0\.1 640x480' 30 >/dev/null || fd_fail "fake_camera not ready"

"$bin/camera_probe" --device 127.0.0.1 --frames 3 --out "$FD_TMP/grab" >"$FD_TMP/probe.out" 2>&1 ||
  fd_fail "camera_probe failed: $(cat "$FD_TMP/probe.out")"
cat "$FD_TMP/probe.out" >&2
grep -q 'format=Mono8' "$FD_TMP/probe.out" || fd_fail "not Mono8"
[[ $(grep -c '^frame [0-9]* id=.* size=640x480 bytes=307200 ' "$FD_TMP/probe.out") -eq 3 ]] || fd_fail "not 3 whole frames"
grep -Eq '^counters .* grabbed=3 timeouts=0 incomplete=0 flushed=0 dropped=0 ' "$FD_TMP/probe.out" || fd_fail "counters"

"$bin/camera_probe" --device 127.0.0.1 --frames 1 --pixel-format MONO16 --out "$FD_TMP/grab16" >"$FD_TMP/probe16.out" 2>&1 ||
  fd_fail "camera_probe MONO16 failed: $(cat "$FD_TMP/probe16.out")"
grep -q 'format=Mono16' "$FD_TMP/probe16.out" || fd_fail "not Mono16"
if "$bin/camera_probe" --device 127.0.0.1 --frames 1 --pixel-format MONO12 >"$FD_TMP/probe12.out" 2>&1; then
  fd_fail "MONO12 accepted by a camera without it"
fi
grep -q "camera 127.0.0.1: set PixelFormat Mono12: .*not an entry" "$FD_TMP/probe12.out" || fd_fail "$(cat "$FD_TMP/probe12.out")"

"$bin/fake_camera" --scene "$scene" --focus-m 2 --fixed-seed 5 --render-only "$FD_TMP/ref_2m.png" || fd_fail "render 2 m"
"$bin/fake_camera" --scene "$scene" --focus-m 4 --fixed-seed 5 --render-only "$FD_TMP/ref_4m.png" || fd_fail "render 4 m"

/usr/bin/python3 - "$FD_TMP" <<'PY' || fd_fail "grabbed frames do not match the rendering"
import sys, cv2, numpy as np
d = sys.argv[1]
ref2 = cv2.imread(d + "/ref_2m.png", cv2.IMREAD_UNCHANGED).astype(int)
ref4 = cv2.imread(d + "/ref_4m.png", cv2.IMREAD_UNCHANGED).astype(int)
for i in range(3):
    g = cv2.imread(f"{d}/grab_{i:03d}.png", cv2.IMREAD_UNCHANGED).astype(int)
    assert g.shape == ref2.shape == (480, 640), g.shape
    diff2 = int(np.abs(g - ref2).max())
    diff4 = float(np.abs(g - ref4).mean())
    print(f"frame {i}: max |grab - render(2 m)| = {diff2}, mean |grab - render(4 m)| = {diff4:.2f}", file=sys.stderr)
    assert diff2 == 0, "differs from the 2 m rendering"
    assert diff4 > 1.0, "the 4 m rendering is as close: the focus is not applied"
g16 = cv2.imread(f"{d}/grab16_000.png", cv2.IMREAD_UNCHANGED)
assert g16.dtype == np.uint16, g16.dtype
assert int(np.abs(g16.astype(int) - ref2 * 257).max()) == 0, "Mono16 is not the rendering x 257"
print("Mono16 frame = rendering x 257", file=sys.stderr)
PY

fd_stop fake_camera || fd_fail "fake_camera did not exit cleanly on SIGTERM (status $?)"
grep -q 'stopping after 4 frames' "$FD_TMP/fake_camera.err" || fd_fail "fake_camera did not count 4 frames"
fd_log "PASS"
