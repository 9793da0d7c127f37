#!/usr/bin/env bash
# The production acquisition against the simulated lens (lens_emulator + lens_control) and camera (fake_camera, which
# follows the lens's LensState), with two stand-in focus workers: 3 sweeps of 8 planes, every frame of every sweep
# delivered exactly once, spread over both workers, with the plane's focus distance; and the focus really follows
# the lens: of each sweep's frames, the one focused nearest 2 m is the sharpest on the 2 m object. Then a run
# without end stops cleanly on SIGTERM.
source "$(dirname "$0")/lib.sh"
fd_init "$@"
source "$FD_LIB_DIR/acquisition_setup.sh"

acq_deployment 8 "min_workers: 2"
acq_start_lens
acq_start_camera
acq_start_sink sink1 1
acq_start_sink sink2 2
acq_run 90
[[ $acq_status -eq 0 ]] || fd_fail "acquisition exited $acq_status"
[[ $(grep -Ec '^sweep [0-9]+: 8/8 frames in ' "$FD_TMP/acquisition.out") -eq 3 ]] || fd_fail "not 3 complete sweeps"
grep -q ' 3 sweeps complete, 0 aborted; 24 frames published, 0 resent, 0 lost' "$FD_TMP/acquisition.err" ||
  fd_fail "acquisition's summary: $(tail -n 1 "$FD_TMP/acquisition.err")"
sleep 0.5  # the last frames' lines

/usr/bin/python3 - "$FD_TMP" <<'PY' || fd_fail "frames delivered wrongly"
import re, sys, glob, cv2, numpy as np
d = sys.argv[1]
got = {}
per_worker = {}
for name, wid in (("sink1", 1), ("sink2", 2)):
    for line in open(f"{d}/{name}.out"):
        m = re.match(r"frame sweep=(\d+) plane=(\d+) worker=(\d+) .* focus_m=([0-9.e+-]+) .* size=640x480", line)
        if not m:
            continue
        key = (int(m.group(1)), int(m.group(2)))
        assert int(m.group(3)) == wid, f"{name} got a frame for worker {m.group(3)}"
        assert key not in got, f"{key} delivered twice"
        got[key] = float(m.group(4))
        per_worker[wid] = per_worker.get(wid, 0) + 1
sweeps = sorted({s for s, _ in got})
assert len(sweeps) == 3, sweeps
for s in sweeps:
    planes = sorted(p for t, p in got if t == s)
    assert planes == list(range(1, 9)), (s, planes)
assert per_worker.get(1, 0) >= 6 and per_worker.get(2, 0) >= 6, f"unbalanced: {per_worker}"
print(f"frames per worker: {per_worker}", file=sys.stderr)
# Sharpness (variance of the Laplacian) on the 2 m object, the centre of the three-object scene.
for s in sweeps:
    sharp = {}
    for p in range(1, 9):
        f = glob.glob(f"{d}/sink*/sweep{s}_plane{p}.png")[0]
        img = cv2.imread(f, cv2.IMREAD_UNCHANGED).astype(np.float32)
        sharp[p] = float(cv2.Laplacian(img[200:310, 260:380], cv2.CV_32F).var())
    best = max(sharp, key=sharp.get)
    nearest = min(range(1, 9), key=lambda p: abs(1 / got[(s, p)] - 1 / 2.0))
    print(f"sweep {s}: sharpest plane {best} ({got[(s, best)]:.2f} m), nearest 2 m: plane {nearest}", file=sys.stderr)
    assert abs(best - nearest) <= 1, "the sharpest frame is not focused near the 2 m object"
PY

# Run forever, then SIGTERM: a clean exit (0), the interrupted sweep reported as stopped.
sed -i 's/^  sweeps: 3$/  sweeps: 0/' "$FD_TMP/deploy.yaml"
fd_start acquisition_forever "$FD_BUILD/services/acquisition/acquisition" --config "$FD_TMP/deploy.yaml"
fd_wait_line "$FD_TMP/acquisition_forever.out" '^sweep [0-9]+: 8/8 frames' 30 >/dev/null || fd_fail "no sweep"
fd_stop acquisition_forever || fd_fail "acquisition did not exit 0 on SIGTERM (status $?)"
grep -q ' sweeps complete, ' "$FD_TMP/acquisition_forever.err" || fd_fail "no summary after SIGTERM"

fd_stop fake_camera || fd_fail "fake_camera did not stop cleanly"
# Every frame was rendered where the emulated lens was at its exposure (emulated_lens_optics.hpp), none while it moved.
grep -Eq "stopping after ([0-9]+) frames, [0-9]+ lens states applied, 0 ignored, \\1 at the emulated lens's power$" \
  "$FD_TMP/fake_camera.err" ||
  fd_fail "fake_camera: $(tail -n 1 "$FD_TMP/fake_camera.err")"
fd_log "PASS"
