#!/usr/bin/env bash
# Continuous sweep, the camera vanishes and comes back: Aravis' GigE Vision fake camera (arv-fake-gv-camera-0.8,
# free-running) is killed while acquisition sweeps on the emulated lens's triangle. acquisition reports the loss,
# aborts the ramp being collected (ABORTED, never a sweep), takes no sweeps while the camera is away, reopens it by
# itself with the doubling delay when it is started again, and whole sweeps resume on the triangle still running
# (not asked for again). Times are measured: kill → loss reported, restart → reopened, restart → next whole sweep.
source "$(dirname "$0")/lib.sh"
fd_init "$@"
source "$FD_LIB_DIR/acquisition_setup.sh"

acq_deployment 4 "mode: continuous" "period_ms: 400" "frame_stamp: system"
sed -i -e 's/^  sweeps: 3$/  sweeps: 0/' \
  -e 's/^  timeout_ms: 500$/  timeout_ms: 1000\n  trigger: free_run\n  frame_rate_hz: 25\n  reopen_period_ms: 100\n  reopen_max_period_ms: 400/' \
  "$FD_TMP/deploy.yaml"
grep -q '^  reopen_max_period_ms: 400' "$FD_TMP/deploy.yaml" || fd_fail "deployment edit failed"
acq_start_lens
acq_start_arv_fake arv1
acq_start_sink sink1 1
fd_start acquisition timeout 120 "$FD_BUILD/services/acquisition/acquisition" --config "$FD_TMP/deploy.yaml"
SWEEP='^sweep [0-9]+: ([0-9]+)/\1 frames \(rising ramp'
fd_wait_line "$FD_TMP/acquisition.out" "$SWEEP" 60 >/dev/null || fd_fail "no sweep completed"

cat >"$FD_TMP/watch.py" <<'PY'
import os, signal, sys, time
sys.path.insert(0, sys.argv[4])
from watch_lib import Logs
pid, tmp, sweep = int(sys.argv[1]), sys.argv[2], sys.argv[3].replace(r"\1", r"\d+")
logs = Logs(tmp)
lines, wait = logs.lines, logs.wait
whole = lambda: logs.count("acquisition.out", sweep)
t0 = time.monotonic(); os.kill(pid, signal.SIGKILL)
t_lost = wait("acquisition.err", r"continuous: camera lost", 30)
at_loss = whole()
time.sleep(2.0)
during = whole() - at_loss
out_lines = len(lines("acquisition.out"))
print("restart", flush=True)
while not os.path.exists(f"{tmp}/restarted"):
    time.sleep(0.001)
t1 = time.monotonic()
t_back = wait("acquisition.err", r"camera back after", 60)
t_sweep = wait("acquisition.out", sweep, 60, after=out_lines)
print(f"lost_ms={(t_lost - t0) * 1e3:.0f} whole_sweeps_while_away={during} "
      f"reopened_ms={(t_back - t1) * 1e3:.0f} first_whole_sweep_ms={(t_sweep - t1) * 1e3:.0f}", flush=True)
PY
fd_start watcher /usr/bin/python3 "$FD_TMP/watch.py" "$(fd_pid arv1)" "$FD_TMP" "$SWEEP" "$FD_LIB_DIR"
fd_wait_line "$FD_TMP/watcher.out" '^restart$' 60 >/dev/null || fd_fail "the loss was not reported: $(cat "$FD_TMP/watcher.out")"
fd_start arv2 arv-fake-gv-camera-0.8 -i 127.0.0.1 -s ARV01  # no probe: it would compete with acquisition's reopen
touch "$FD_TMP/restarted"
status=0
wait "$(fd_pid watcher)" || status=$?
((status == 0)) || fd_fail "watcher: $(cat "$FD_TMP/watcher.out" "$FD_TMP/watcher.err")"
times=$(grep '^lost_ms=' "$FD_TMP/watcher.out")
fd_log "$times"
[[ $times == *" whole_sweeps_while_away=0 "* ]] || fd_fail "a sweep completed while the camera was away"
status=0
fd_stop acquisition 20 || status=$?
[[ $status -eq 0 || $status -eq 1 ]] || fd_fail "acquisition exited $status"
summary=$(grep 'acquisition: continuous: [0-9]* sweeps' "$FD_TMP/acquisition.err")
fd_log "$summary"
grep -E '^ramp -?[0-9]+ \(rising\): [0-9]+ frames collected, ABORTED: camera lost' "$FD_TMP/acquisition.out" >&2 ||
  fd_log "(the camera was lost between ramps: no ramp to abort)"
grep -Eq 'camera lost \(camera 127\.0\.0\.1: .*\); sweeps paused|continuous: camera lost \(' "$FD_TMP/acquisition.err" ||
  fd_fail "the loss is not said"
[[ $summary == *"camera pauses 1 (losses 1, reopens 1)"* ]] || fd_fail "summary: not one loss and one reopen"
# The triangle was not asked for again: the lens ran on while the camera was away.
origins=$(grep -oE 'origin [0-9.]+ s' "$FD_TMP/acquisition.err" | sort -u | wc -l)
((origins == 1)) || fd_fail "the triangle was asked for again for a camera loss ($origins waveform origins)"
if grep -E '^sweep [0-9]+: ([0-9]+)/([0-9]+) frames' "$FD_TMP/acquisition.out" | grep -vE '^sweep [0-9]+: ([0-9]+)/\1 frames'; then
  fd_fail "a sweep went out with frames missing"
fi
fd_log "PASS"
