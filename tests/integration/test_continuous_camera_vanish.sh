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
acq_start_sink sink1 1 --health acquisition
fd_start acquisition timeout 120 "$FD_BUILD/services/acquisition/acquisition" --config "$FD_TMP/deploy.yaml"
SWEEP='^sweep [0-9]+: ([0-9]+)/\1 frames \(rising ramp'
fd_wait_line "$FD_TMP/acquisition.out" "$SWEEP" 60 >/dev/null || fd_fail "no sweep completed"

acq_camera_vanish arv1 'continuous: camera lost' '^sweep \d+: \d+/\d+ frames \(rising ramp'
acq_stop_continuous 20
grep -E '^ramp -?[0-9]+ \(rising\): [0-9]+ frames collected, ABORTED: camera lost' "$FD_TMP/acquisition.out" >&2 ||
  fd_log "(the camera was lost between ramps: no ramp to abort)"
grep -Eq 'camera lost \(camera 127\.0\.0\.1: .*\); sweeps paused|continuous: camera lost \(' "$FD_TMP/acquisition.err" ||
  fd_fail "the loss is not said"
[[ $SUMMARY == *"camera pauses 1 (losses 1, reopens 1)"* ]] || fd_fail "summary: not one loss and one reopen"
# ServiceHealth counts continuous sweeps as it counts stepped ones (they stayed 0 once).
fd_wait_line "$FD_TMP/sink1.out" '^health_counters service=acquisition .* sweeps_completed=[1-9]' 10 >/dev/null ||
  fd_fail "ServiceHealth: no sweeps_completed > 0 ($(grep '^health_counters service=acquisition' "$FD_TMP/sink1.out" | tail -n 1))"
# The triangle was not asked for again: the lens ran on while the camera was away.
origins=$(grep -oE 'origin [0-9.]+ s' "$FD_TMP/acquisition.err" | sort -u | wc -l)
((origins == 1)) || fd_fail "the triangle was asked for again for a camera loss ($origins waveform origins)"
fd_log "PASS"
