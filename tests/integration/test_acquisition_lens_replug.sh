#!/usr/bin/env bash
# The lens unplugged and plugged back during a run (lens_emulator --link, SIGUSR2): lens_control reports the loss,
# acquisition pauses its sweeps (starts none while the lens is away: they are not used up as aborted ones), and
# both resume by themselves when the lens returns; the run then completes its sweeps. Times are measured.
source "$(dirname "$0")/lib.sh"
fd_init "$@"
source "$FD_LIB_DIR/acquisition_setup.sh"

acq_deployment 4 "sweep_interval_ms: 150"
sed -i 's/^  sweeps: 3$/  sweeps: 12/; s/^  settle_time_s: 0.002$/  settle_time_s: 0.002\n  reconnect_period_s: 0.2/' \
  "$FD_TMP/deploy.yaml"
grep -q 'reconnect_period_s: 0.2' "$FD_TMP/deploy.yaml" || fd_fail "deployment edit failed"

acq_start_lens_link
acq_start_camera
acq_start_sink sink1 1
fd_start acquisition timeout 120 "$FD_BUILD/services/acquisition/acquisition" --config "$FD_TMP/deploy.yaml"
fd_wait_line "$FD_TMP/acquisition.out" '^sweep [0-9]+: 4/4 frames' 30 >/dev/null || fd_fail "no sweep completed"

# Unplug, hold it out for 1.5 s, plug it back: the watcher times the pause and the resume from the signals.
/usr/bin/python3 - "$(fd_pid lens_emulator)" "$FD_TMP" >"$FD_TMP/times" <<'PY' || fd_fail "pause/resume: $(cat "$FD_TMP/times")"
import os, signal, sys, time
pid, tmp = int(sys.argv[1]), sys.argv[2]
def lines(name):
    with open(f"{tmp}/{name}") as f:
        return f.read().splitlines()
def wait(name, text, limit_s):
    t0 = time.monotonic()
    while not any(text in l for l in lines(name)):
        if time.monotonic() - t0 > limit_s:
            sys.exit(f"no '{text}' in {name} within {limit_s} s")
        time.sleep(0.001)
    return time.monotonic()
t0 = time.monotonic(); os.kill(pid, signal.SIGUSR2)
t_paused = wait("acquisition.err", "lens lost, sweeps paused", 5)
sweeps_at_pause = sum(l.startswith("sweep ") for l in lines("acquisition.out"))
time.sleep(1.5)
sweeps_during = sum(l.startswith("sweep ") for l in lines("acquisition.out")) - sweeps_at_pause
t1 = time.monotonic(); os.kill(pid, signal.SIGUSR2)
t_back = wait("lens_control.err", "reconnected to", 10)
t_resumed = wait("acquisition.err", "lens back, sweeps resume", 10)
print(f"paused_ms={(t_paused - t0) * 1e3:.0f} sweeps_during_pause={sweeps_during} "
      f"lens_back_ms={(t_back - t1) * 1e3:.0f} resumed_ms={(t_resumed - t1) * 1e3:.0f}")
PY
fd_log "$(cat "$FD_TMP/times")"
grep -q ' sweeps_during_pause=0 ' "$FD_TMP/times" || fd_fail "sweeps went on while the lens was away"
fd_wait_line "$FD_TMP/acquisition.err" ' sweeps complete, ' 60 >/dev/null || fd_fail "acquisition did not finish"
status=0
fd_stop acquisition 10 || status=$?
[[ $status -eq 0 || $status -eq 1 ]] || fd_fail "acquisition exited $status"
summary=$(grep ' sweeps complete, ' "$FD_TMP/acquisition.err")
fd_log "$summary"
complete=$(sed -E 's/.* ([0-9]+) sweeps complete, ([0-9]+) aborted.*/\1/' <<<"$summary")
aborted=$(sed -E 's/.* ([0-9]+) sweeps complete, ([0-9]+) aborted.*/\2/' <<<"$summary")
# At most the interrupted sweep, and one begun in the few ms between the failed command and the loss report (it
# aborts at once with 0 frames), are aborted.
((complete + aborted == 12 && aborted <= 2)) || fd_fail "expected 12 sweeps, at most 2 aborted"
grep -q 'lens_control lost the lens' "$FD_TMP/acquisition.err" || fd_fail "the pause is not said with its reason"
fd_log "PASS"
