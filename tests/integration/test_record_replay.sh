#!/usr/bin/env bash
# focusdepth record / replay against the simulated live stack (lens_emulator + lens_control, fake_camera, acquisition,
# a stand-in focus worker): 3 sweeps of 10 planes recorded while acquisition runs; each recorded frame is the very
# frame the worker received (pixels, plane, focus distance); a recorded sweep.yaml gives a depth map with
# `focusdepth depth` (the 2 m object near 2 m); replaying the recording through 2 focus_measure workers + depth_fit
# gives 3 complete maps, and --original-rate takes as long as the recording did. A second recording stopped by
# SIGTERM leaves only whole sweep directories. Bad input: an unwritable -o, a directory with sweeps in it already,
# --original-rate of a sweep without stamps, sweeps larger than record's --max-sweep-mb.
source "$(dirname "$0")/lib.sh"
fd_init "$@"
source "$FD_LIB_DIR/acquisition_setup.sh"
CLI=$FD_BUILD/tools/focusdepth/focusdepth
FM=$FD_BUILD/services/focus_measure/focus_measure
DF=$FD_BUILD/services/depth_fit/depth_fit
PLANES=10

# Bad input first (no DDS traffic needed): exit 2 and a message naming the problem.
status=0
"$CLI" record -o /dev/null/rec --timeout 1 >/dev/null 2>"$FD_TMP/bad_dir.err" || status=$?
[[ $status -eq 2 ]] && grep -q '/dev/null/rec: cannot make the output directory' "$FD_TMP/bad_dir.err" ||
  fd_fail "record into an unwritable directory: status $status, $(cat "$FD_TMP/bad_dir.err")"
mkdir -p "$FD_TMP/used/sweep_000001"
status=0
"$CLI" record -o "$FD_TMP/used" --timeout 1 >/dev/null 2>"$FD_TMP/used.err" || status=$?
[[ $status -eq 2 ]] && grep -q 'already holds recorded sweeps (sweep_000001)' "$FD_TMP/used.err" ||
  fd_fail "record into a used directory: status $status, $(cat "$FD_TMP/used.err")"

# The live stack; acquisition sweeps until stopped, 300 ms start to start (so the recording has a rate of its own).
acq_deployment $PLANES "min_workers: 1" "sweep_interval_ms: 300"
sed -i 's/^  sweeps: 3$/  sweeps: 0/' "$FD_TMP/deploy.yaml"
acq_start_lens
acq_start_camera
acq_start_sink sink 0
fd_start record "$CLI" record -o "$FD_TMP/rec" --config "$FD_TMP/deploy.yaml" --sweeps 3 --timeout 120
fd_wait_line "$FD_TMP/record.out" '^record: listening on ' 20 >/dev/null || fd_fail "record did not start"
fd_start acquisition "$FD_BUILD/services/acquisition/acquisition" --config "$FD_TMP/deploy.yaml"
status=0
wait "$(fd_pid record)" || status=$?
cat "$FD_TMP/record.out" >&2
[[ $status -eq 0 ]] || fd_fail "record exited $status: $(cat "$FD_TMP/record.err")"
[[ $(grep -Ec "^sweep [0-9]+: $PLANES/$PLANES frames, 0\.50-10\.00 m, taken in [0-9.]+ s, optics -> " \
  "$FD_TMP/record.out") -eq 3 ]] || fd_fail "not 3 sweeps recorded"
grep -Eq "^record: 3 sweeps recorded \(30 frames\) in .*; sweeps recorded$" "$FD_TMP/record.out" ||
  fd_fail "record's summary: $(tail -n 1 "$FD_TMP/record.out")"

# SIGTERM while recording: exit 0, every sweep directory whole.
fd_start record2 "$CLI" record -o "$FD_TMP/rec2" --config "$FD_TMP/deploy.yaml"
fd_wait_line "$FD_TMP/record2.out" "^sweep [0-9]+: $PLANES/$PLANES frames" 60 >/dev/null || fd_fail "record2: no sweep"
sleep 0.15  # most likely inside the next sweep
fd_stop record2 || fd_fail "record did not exit 0 on SIGTERM (status $?)"
cat "$FD_TMP/record2.out" >&2
grep -Eq '; stopped \(signal\)$' "$FD_TMP/record2.out" || fd_fail "record2's summary: $(tail -n 1 "$FD_TMP/record2.out")"
fd_stop acquisition || fd_log "acquisition exited $? on SIGTERM"
sleep 0.5  # the sink's last lines
fd_stop sink || true
fd_stop fake_camera || true
fd_stop lens_control || true
fd_stop lens_emulator || true

# Each recorded sweep: what the worker got, frame for frame; loads as a manifest with stamps and optics.
/usr/bin/python3 - "$FD_TMP" $PLANES <<'PY' || fd_fail "recording wrong"
import glob, os, re, sys, cv2, numpy as np, yaml
d, planes = sys.argv[1], int(sys.argv[2])
sink = {}
for line in open(f"{d}/sink.out"):
    m = re.match(r"frame sweep=(\d+) plane=(\d+) .* focus_m=([0-9.e+-]+) ", line)
    if m:
        sink[(int(m.group(1)), int(m.group(2)))] = float(m.group(3))
for rec, want in (("rec", 3), ("rec2", None)):
    names = sorted(os.listdir(f"{d}/{rec}"))
    assert all(re.fullmatch(r"sweep_\d{6}", n) for n in names), f"{rec}: stray entries {names}"
    hidden = [n for n in os.listdir(d) if n.startswith(f".{rec}") or ".partial" in n]
    assert not hidden, f"staging left behind: {hidden}"
    assert want is None or len(names) == want, f"{rec}: {names}"
    assert names, f"{rec}: nothing recorded"
    for n in names:
        s = int(n[6:])
        y = yaml.safe_load(open(f"{d}/{rec}/{n}/sweep.yaml"))
        frames = y["frames"]
        assert "optics" in y, f"{n}: no optics"
        assert [f["index"] for f in frames] == list(range(1, planes + 1)), f"{n}: indices"
        stamps = [f["stamp_ns"] for f in frames]
        assert stamps == sorted(stamps) and stamps[-1] > stamps[0], f"{n}: stamps {stamps}"
        assert len(os.listdir(f"{d}/{rec}/{n}")) == planes + 1, f"{n}: files {os.listdir(f'{d}/{rec}/{n}')}"
        for f in frames:
            p = f["index"]
            assert abs(f["focus_distance_m"] - sink[(s, p)]) < 1e-4, f"{n} plane {p}: distance"
            a = cv2.imread(f"{d}/{rec}/{n}/{f['file']}", cv2.IMREAD_UNCHANGED)
            b = cv2.imread(f"{d}/sink/sweep{s}_plane{p}.png", cv2.IMREAD_UNCHANGED)
            assert a is not None and b is not None and a.shape == b.shape and np.array_equal(a, b), \
                f"{n} plane {p}: pixels differ from the worker's frame"
    print(f"{rec}: {len(names)} sweeps, every frame equal to the worker's", file=sys.stderr)
PY

# Offline depth from a recorded sweep: the 2 m object comes out near 2 m.
FIRST=$(ls "$FD_TMP/rec" | head -n 1)
"$CLI" depth "$FD_TMP/rec/$FIRST/sweep.yaml" -o "$FD_TMP/offline" >"$FD_TMP/depth.out" 2>&1 ||
  fd_fail "focusdepth depth of the recording: $(cat "$FD_TMP/depth.out")"
/usr/bin/python3 - "$FD_TMP/offline/depth.tiff" <<'PY' || fd_fail "offline depth of the recording wrong"
import sys, cv2, numpy as np
depth = cv2.imread(sys.argv[1], cv2.IMREAD_UNCHANGED)
h, w = depth.shape
centre = depth[int(h * 210 / 480):int(h * 300 / 480), int(w * 270 / 640):int(w * 370 / 640)]
known = centre[np.isfinite(centre)]
median = float(np.median(known)) if known.size else float("nan")
print(f"recorded sweep, focusdepth depth: 2 m object median {median:.2f} m over {known.size} of {centre.size} cells",
      file=sys.stderr)
sys.exit(0 if known.size > 0.5 * centre.size and abs(median - 2.0) < 0.3 else 1)
PY

# Replay of the recording through the pipeline: 3 complete maps, as fast as the workers take them, then at the
# recorded pace (which can only come out slower, never faster, than recorded).
CONFIG=$FD_SOURCE/deploy/config/local.yaml
fd_start fm0 "$FM" --config "$CONFIG" --worker-id 0
fd_start fm1 "$FM" --config "$CONFIG" --worker-id 1
fd_start depth_fit "$DF" --config "$CONFIG"
# A recorder with a per-sweep budget of 1 MiB listens too: the 10 frames of 300 KiB do not fit, so the frames past
# the budget are refused (counted) and no sweep is written, instead of held whatever they cost.
fd_start record3 "$CLI" record -o "$FD_TMP/rec3" --config "$CONFIG" --max-sweep-mb 1 --sweep-timeout 1
fd_wait_line "$FD_TMP/record3.out" '^record: listening on ' 20 >/dev/null || fd_fail "record3 did not start"
"$CLI" replay "$FD_TMP"/rec/sweep_*/sweep.yaml --workers 2 --require-complete --wait 10 \
  >"$FD_TMP/replay.out" 2>"$FD_TMP/replay.err" || { cat "$FD_TMP/replay.out" "$FD_TMP/replay.err" >&2; fd_fail "replay"; }
cat "$FD_TMP/replay.out" >&2
grep -q "depth maps 3 complete, 0 incomplete, 0 missing; frames lost 0" "$FD_TMP/replay.out" || fd_fail "maps lost"
sleep 1.5  # record3 gives the incomplete sweeps up after its --sweep-timeout
fd_stop record3 || fd_fail "record3 did not exit 0 on SIGTERM"
cat "$FD_TMP/record3.out" >&2
grep -Eq '^record: 0 sweeps recorded .* ([1-9][0-9]*) refused \(outside the sweep or over --max-sweep-mb\)' \
  "$FD_TMP/record3.out" || fd_fail "record --max-sweep-mb 1: $(tail -n 1 "$FD_TMP/record3.out")"
grep -q 'skipped, incomplete: 3/10 frames' "$FD_TMP/record3.out" || fd_fail "record3: no sweep cut at 3 frames"
[[ ! -e $FD_TMP/rec3 ]] || [[ -z $(ls "$FD_TMP/rec3") ]] || fd_fail "record3 wrote $(ls "$FD_TMP/rec3")"
"$CLI" replay "$FD_TMP"/rec/sweep_*/sweep.yaml --workers 2 --original-rate --require-complete --wait 10 \
  --first-sweep-id 101 >"$FD_TMP/replay_orig.out" 2>"$FD_TMP/replay_orig.err" ||
  { cat "$FD_TMP/replay_orig.out" "$FD_TMP/replay_orig.err" >&2; fd_fail "replay --original-rate"; }
cat "$FD_TMP/replay_orig.out" >&2
grep -q "depth maps 3 complete, 0 incomplete, 0 missing; frames lost 0" "$FD_TMP/replay_orig.out" ||
  fd_fail "maps lost at the original rate"
/usr/bin/python3 - "$FD_TMP" <<'PY' || fd_fail "--original-rate did not follow the recorded stamps"
import glob, re, sys, yaml
d = sys.argv[1]
stamps = [f["stamp_ns"] for p in sorted(glob.glob(f"{d}/rec/sweep_*/sweep.yaml")) for f in yaml.safe_load(open(p))["frames"]]
recorded_s = (stamps[-1] - stamps[0]) * 1e-9
out = open(f"{d}/replay_orig.out").read()
planned = float(re.search(r"original rate: 30 frames over ([0-9.]+) s as recorded", out).group(1))
sent = float(re.search(r"30 of 30 frames sent in ([0-9.]+) s", out).group(1))
print(f"recorded span {recorded_s:.3f} s, planned {planned:.3f} s, sent in {sent:.3f} s", file=sys.stderr)
sys.exit(0 if abs(planned - recorded_s) < 0.002 and sent >= 0.95 * recorded_s and recorded_s > 0.5 else 1)
PY

# --original-rate needs stamps: a rendered sweep has none.
"$CLI" render "$FD_SOURCE/deploy/scenes/three_objects.yaml" -o "$FD_TMP/rendered" --plan depth_of_field --frames 5 \
  >/dev/null || fd_fail "render failed"
status=0
"$CLI" replay "$FD_TMP/rendered/sweep.yaml" --original-rate --discovery-timeout 1 >/dev/null 2>"$FD_TMP/nostamps.err" ||
  status=$?
[[ $status -eq 2 ]] && grep -q 'no stamp_ns for its frames, so no original rate' "$FD_TMP/nostamps.err" ||
  fd_fail "replay --original-rate without stamps: status $status, $(cat "$FD_TMP/nostamps.err")"

# A worker that never reports (there is no worker 2): replay tries once more with a new participant, then exits 1.
status=0
"$CLI" replay "$FD_TMP/rendered/sweep.yaml" --workers 3 --discovery-timeout 1 >/dev/null 2>"$FD_TMP/noworker.err" ||
  status=$?
[[ $status -eq 1 && $(grep -c 'not every focus worker 0..2 reported within 1' "$FD_TMP/noworker.err") -eq 2 ]] &&
  grep -q 'WARN .*trying again with a new participant' "$FD_TMP/noworker.err" ||
  fd_fail "replay with a missing worker: status $status, $(cat "$FD_TMP/noworker.err")"

fd_stop depth_fit || fd_fail "depth_fit did not exit cleanly"
fd_stop fm0 || fd_fail "focus_measure 0 did not exit cleanly"
fd_stop fm1 || fd_fail "focus_measure 1 did not exit cleanly"
fd_log "PASS"
