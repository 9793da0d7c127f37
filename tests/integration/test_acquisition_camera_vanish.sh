#!/usr/bin/env bash
# The camera vanishes during a run and comes back: Aravis' GigE Vision fake camera (arv-fake-gv-camera-0.8) is
# killed while acquisition sweeps with the emulated lens. acquisition reports the loss (stderr line, ServiceHealth
# FAILED with camera_losses=1), the sweep in progress is reported ABORTED (never complete) and no sweep completes
# while the camera is away; when the camera is started again acquisition reopens it by itself (camera_reopens=1,
# ServiceHealth OK again) and whole sweeps resume. The stream counters are read from ServiceHealth throughout.
# Times are measured: kill → loss reported, restart → camera reopened, restart → next whole sweep.
source "$(dirname "$0")/lib.sh"
fd_init "$@"
source "$FD_LIB_DIR/acquisition_setup.sh"

acq_deployment 4 "sweep_interval_ms: 100"
sed -i 's/^  sweeps: 3$/  sweeps: 0/; s/^  timeout_ms: 500$/  timeout_ms: 1000\n  reopen_period_ms: 100\n  reopen_max_period_ms: 400/' \
  "$FD_TMP/deploy.yaml"
grep -q '^  reopen_max_period_ms: 400' "$FD_TMP/deploy.yaml" || fd_fail "deployment edit failed"
acq_start_lens
acq_start_arv_fake arv1
acq_start_sink sink1 1 --health acquisition
fd_start acquisition timeout 300 "$FD_BUILD/services/acquisition/acquisition" --config "$FD_TMP/deploy.yaml"
fd_wait_line "$FD_TMP/acquisition.out" '^sweep [0-9]+: 4/4 frames' 60 >/dev/null || fd_fail "no sweep completed"
fd_wait_line "$FD_TMP/sink1.out" '^health_counters service=acquisition state=1 .* camera_grabbed=([4-9]|[1-9][0-9]+) ' 20 \
  >/dev/null || fd_fail "no camera counters in ServiceHealth"
fd_log "before: $(grep '^health_counters ' "$FD_TMP/sink1.out" | tail -n 1)"

# Kill the camera, keep it away 2 s, start it again (acq_camera_vanish: the watcher times what acquisition says);
# ServiceHealth must say FAILED with camera_losses=1 after the loss.
acq_camera_vanish arv1 'camera lost, sweeps paused' '^sweep \d+: 4/4 frames' \
  sink1.out '^health_counters service=acquisition state=3 .* camera_losses=1 '
fd_wait_line "$FD_TMP/sink1.out" '^health_counters service=acquisition state=1 .* camera_reopens=1 ' 20 >/dev/null ||
  fd_fail "no OK ServiceHealth with camera_reopens=1 after the reopen"
fd_log "after: $(grep '^health_counters ' "$FD_TMP/sink1.out" | tail -n 1)"

# The sweep the camera died in is reported aborted with the reason, and nothing aborted is ever called complete.
grep -Eq '^sweep [0-9]+: [0-3]/4 frames .*ABORTED: .*camera lost' "$FD_TMP/acquisition.out" ||
  fd_fail "no sweep reported aborted for the camera loss"
grep -E '^sweep [0-9]+: 4/4 frames' "$FD_TMP/acquisition.out" | grep -q ABORTED && fd_fail "a whole sweep marked aborted"
grep -Eq 'camera lost \(camera 127\.0\.0\.1: .*\); sweeps paused' "$FD_TMP/acquisition.err" ||
  fd_fail "the loss is not said with its reason"
fd_wait_line "$FD_TMP/sink1.out" '^health service=acquisition .* last_error=.*camera' 10 >/dev/null ||
  fd_fail "ServiceHealth's last_error does not name the camera"
status=0
fd_stop acquisition 20 || status=$?
[[ $status -eq 0 || $status -eq 1 ]] || fd_fail "acquisition exited $status"
summary=$(grep ' sweeps complete, ' "$FD_TMP/acquisition.err")
fd_log "$summary"
grep -q 'camera losses 1, reopens 1;' <<<"$summary" || fd_fail "summary: $summary"
fd_log "PASS"
