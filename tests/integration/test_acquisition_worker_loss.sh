#!/usr/bin/env bash
# A focus worker dies (abruptly, no DDS goodbye) after its third frame. acquisition notices (liveliness / silence),
# drops it from the rotation and re-sends every frame it had been sent to the surviving worker: in the end the
# survivor holds every plane of every sweep, and the summary counts the lost worker and the resent frames.
source "$(dirname "$0")/lib.sh"
fd_init "$@"
source "$FD_LIB_DIR/acquisition_setup.sh"

acq_deployment 8 "keep_sweeps: 4" "sweep_interval_ms: 400" "min_workers: 2"
sed -i "s/^  worker_timeout_ms: 1000$/  worker_timeout_ms: 2000/" "$FD_TMP/deploy.yaml"  # a loaded machine delays heartbeats
sed -i 's/^  sweeps: 3$/  sweeps: 4/' "$FD_TMP/deploy.yaml"
acq_start_lens
acq_start_camera
acq_start_sink sink1 1 --crash-after 3
acq_start_sink sink2 2
acq_run 90
[[ $acq_status -eq 0 ]] || fd_fail "acquisition exited $acq_status"
fd_wait_line "$FD_TMP/sink1.out" '^crashing' 1 >/dev/null || fd_fail "worker 1 did not crash as scripted"
fd_alive sink1 && fd_fail "worker 1 still runs"
[[ $(grep -Ec '^sweep [0-9]+: 8/8 frames in ' "$FD_TMP/acquisition.out") -eq 4 ]] || fd_fail "not 4 complete sweeps"
grep -Eq 'focus worker 1 (lost its liveliness|silent for over)' "$FD_TMP/acquisition.err" || fd_fail "loss not reported"
summary=$(grep ' sweeps complete, ' "$FD_TMP/acquisition.err")
resent=$(sed -E 's/.* ([0-9]+) resent.*/\1/' <<<"$summary")
((resent >= 1)) || fd_fail "nothing resent: $summary"
grep -q ', 0 lost;' <<<"$summary" || fd_fail "frames lost: $summary"
grep -q 'workers lost 1' <<<"$summary" || fd_fail "summary: $summary"
sleep 0.5

# Every (sweep, plane) reached the survivor, except the frames worker 1 printed before it died.
/usr/bin/python3 - "$FD_TMP" "$resent" <<'PY' || fd_fail "frames missing after the worker loss"
import re, sys
d, resent = sys.argv[1], int(sys.argv[2])
def frames(name):
    out = []
    for line in open(f"{d}/{name}.out"):
        m = re.match(r"frame sweep=(\d+) plane=(\d+) ", line)
        if m:
            out.append((int(m.group(1)), int(m.group(2))))
    return out
done_by_1, got_by_2 = frames("sink1"), frames("sink2")
assert len(done_by_1) == 3, done_by_1
everything = {(s, p) for s in {k[0] for k in got_by_2} for p in range(1, 9)}
assert len({k[0] for k in got_by_2}) == 4, got_by_2
missing = everything - set(got_by_2) - set(done_by_1)
assert not missing, f"never processed: {sorted(missing)}"
dupes = len(got_by_2) - len(set(got_by_2))
print(f"worker 1 did {len(done_by_1)}, worker 2 got {len(got_by_2)} ({dupes} twice), {resent} resent", file=sys.stderr)
PY
fd_log "PASS"
