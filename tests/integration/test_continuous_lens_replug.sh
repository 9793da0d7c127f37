#!/usr/bin/env bash
# Continuous sweep, the lens unplugged and plugged back during a run (lens_emulator --link, SIGUSR2): lens_control
# reports the loss, acquisition aborts the ramp being collected (ABORTED, never a sweep) and takes no sweeps while
# the lens is away; when lens_control has the lens back (in focal-power mode: the triangle ended with the link)
# acquisition asks for the triangle again, on a new waveform origin, and whole sweeps resume. Then lens_control is
# killed and started again: its LensState lease runs out (a pause), the new one is asked for the triangle (a resume).
# Times are measured.
# Unsecured: secured, the restarted lens_control must authenticate again with every peer before acquisition
# hears it; on the loaded 2-core machine it passed 1 of 2 (resumed 6.2 s after the restart; the failure at load 15
# resumed after 8 s). README "DDS Security".
FD_SECURITY=off
source "$(dirname "$0")/lib.sh"
fd_init "$@"
source "$FD_LIB_DIR/acquisition_setup.sh"

SWEEPS=30
acq_deployment 4 "mode: continuous" "period_ms: 500" "sweeps: $SWEEPS"
sed -i -e '/^  sweeps: 3$/d' -e 's/^  settle_time_s: 0.002$/  settle_time_s: 0.002\n  reconnect_period_s: 0.2/' \
  -e 's/^  timeout_ms: 500$/  timeout_ms: 500\n  trigger: free_run\n  frame_rate_hz: 40/' "$FD_TMP/deploy.yaml"
grep -q 'reconnect_period_s: 0.2' "$FD_TMP/deploy.yaml" && grep -q 'trigger: free_run' "$FD_TMP/deploy.yaml" &&
  [[ $(grep -c '^  sweeps: ' "$FD_TMP/deploy.yaml") -eq 1 ]] || fd_fail "deployment edit failed"

acq_start_lens_link
acq_start_camera
acq_start_sink sink1 1
# timeout: a bound on the whole run (30 sweeps at 2 a second, two pauses); 90 s ran out at load 17.
fd_start acquisition timeout 300 "$FD_BUILD/services/acquisition/acquisition" --config "$FD_TMP/deploy.yaml"
fd_wait_line "$FD_TMP/acquisition.out" '^sweep [0-9]+: [0-9]+/[0-9]+ frames \(rising ramp' 30 >/dev/null ||
  fd_fail "no sweep completed"

# Unplug, hold it out for 1.5 s (three triangle periods), plug it back: the watcher times pause and resume.
/usr/bin/python3 - "$(fd_pid lens_emulator)" "$FD_TMP" "$FD_LIB_DIR" >"$FD_TMP/times" <<'PY' ||
import os, signal, sys, time
sys.path.insert(0, sys.argv[3])
from watch_lib import Logs
pid, logs = int(sys.argv[1]), Logs(sys.argv[2])
SWEEP = r"sweep \d+: \d+/\d+ frames \("
t0 = time.monotonic(); os.kill(pid, signal.SIGUSR2)
t_paused = logs.wait("acquisition.err", r"continuous: lens lost \(", 5)
at_pause = logs.count("acquisition.out", SWEEP)
time.sleep(1.5)
during = logs.count("acquisition.out", SWEEP) - at_pause
t1 = time.monotonic(); os.kill(pid, signal.SIGUSR2)
t_back = logs.wait("lens_control.err", "reconnected to", 10)
t_resumed = logs.wait("acquisition.err", "continuous: sweeps resume", 10)
t_sweep = logs.wait("acquisition.out", SWEEP, 10, after=len(logs.lines("acquisition.out")))
print(f"paused_ms={(t_paused - t0) * 1e3:.0f} sweeps_during_pause={during} "
      f"lens_back_ms={(t_back - t1) * 1e3:.0f} resumed_ms={(t_resumed - t1) * 1e3:.0f} "
      f"first_sweep_after_ms={(t_sweep - t1) * 1e3:.0f}")
PY
  fd_fail "pause/resume: $(cat "$FD_TMP/times")"
fd_log "$(cat "$FD_TMP/times")"
grep -q ' sweeps_during_pause=0 ' "$FD_TMP/times" || fd_fail "sweeps went on while the lens was away"

# lens_control itself killed and started again: its LensState writer's lease (2 s) runs out, acquisition pauses,
# and the new lens_control (the lens in focal-power mode) is asked for the triangle.
count_resumes() { grep -c 'continuous: sweeps resume' "$FD_TMP/acquisition.err"; }
resumes=$(count_resumes)
t0=$(date +%s%N)
kill -KILL "$(fd_pid lens_control)"
fd_wait_line "$FD_TMP/acquisition.err" 'continuous: lens lost \(lens_control gone' 10 >/dev/null ||
  fd_fail "lens_control's death not seen"
t_lost=$(date +%s%N)
fd_start lens_control2 "$FD_BUILD/services/lens_control/lens_control" --config "$FD_TMP/deploy.yaml" --device "$LINK"
t1=$(date +%s%N)
for _ in $(seq 1000); do (($(count_resumes) > resumes)) && break; sleep 0.01; done
(($(count_resumes) > resumes)) || fd_fail "no resume after lens_control's restart"
t_resumed=$(date +%s%N)
grep -q ' INFO lens_control: triangle ' "$FD_TMP/lens_control2.err" || fd_fail "the new lens_control was not asked for the triangle"
fd_log "lens_control killed: pause after $(((t_lost - t0) / 1000000)) ms (the lease), restarted: resumed after $(((t_resumed - t1) / 1000000)) ms"
paused_ms=$(sed -E 's/^paused_ms=([0-9]+) .*/\1/' "$FD_TMP/times")
((paused_ms <= 300)) || fd_fail "pause took $paused_ms ms"
fd_wait_line "$FD_TMP/acquisition.err" 'acquisition: continuous: [0-9]+ sweeps' 60 >/dev/null ||
  fd_fail "acquisition did not finish"
acq_stop_continuous 10
grep -E '^ramp -?[0-9]+ \(rising\): [0-9]+ frames collected, ABORTED: lens lost' "$FD_TMP/acquisition.out" >&2 ||
  fd_log "(the lens was lost between ramps: no ramp to abort)"
[[ $SUMMARY =~ ([0-9]+)\ sweeps,\ ([0-9]+)\ ramps\ aborted ]] || fd_fail "no sweep count in the summary"
((BASH_REMATCH[1] == SWEEPS && BASH_REMATCH[2] <= 2)) || fd_fail "expected $SWEEPS sweeps, at most 2 ramps aborted"
[[ $SUMMARY == *"lens pauses 2,"* ]] || fd_fail "not two lens pauses"
grep -q 'lens_control lost the lens' "$FD_TMP/acquisition.err" || fd_fail "the pause is not said with its reason"
# The triangle was asked for again after the replug: two triangles started, on two waveform origins, and every
# sweep's frames are whole (no frame of the old waveform once the lens was back).
[[ $(cat "$FD_TMP/lens_control.err" "$FD_TMP/lens_control2.err" | grep -c ' INFO lens_control: triangle ') -ge 3 ]] || fd_fail "the triangle was not restarted"
grep -q "the triangle ended with the reconnect (announced)" "$FD_TMP/lens_control.err" || fd_fail "lens_control did not announce the end of the triangle"
origins=$(grep -oE 'origin [0-9.]+ s' "$FD_TMP/acquisition.err" | sort -u | wc -l)
((origins >= 3)) || fd_fail "not three waveform origins ($origins)"
fd_log "PASS"
