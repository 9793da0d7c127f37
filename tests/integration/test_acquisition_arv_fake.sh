#!/usr/bin/env bash
# acquisition streaming from Aravis' own GigE Vision fake camera (arv-fake-gv-camera-0.8, not our fake_camera), with
# the emulated lens: the software trigger is honoured (the stream completes exactly one frame per trigger: a
# free-running camera would complete many more), every sweep is whole, the frames reach the worker and decode, and
# the stream's counters (negotiated packet size, packet resend on) are in acquisition's ServiceHealth.
source "$(dirname "$0")/lib.sh"
fd_init "$@"
source "$FD_LIB_DIR/acquisition_setup.sh"

acq_deployment 4
sed -i 's/^  timeout_ms: 500$/  timeout_ms: 2000\n  packet_resend: true/' "$FD_TMP/deploy.yaml"
grep -q '^  packet_resend: true' "$FD_TMP/deploy.yaml" || fd_fail "deployment edit failed"
acq_start_lens
acq_start_arv_fake arv
acq_start_sink sink1 1 --health acquisition
acq_run 120
[[ $acq_status -eq 0 ]] || fd_fail "acquisition exited $acq_status"
[[ $(grep -c '^sweep [0-9]*: 4/4 frames' "$FD_TMP/acquisition.out") -eq 3 ]] || fd_fail "not 3 whole sweeps"
fd_wait_line "$FD_TMP/sink1.out" '^health_counters service=acquisition .* camera_grabbed=12 ' 10 >/dev/null ||
  fd_fail "no ServiceHealth with camera_grabbed=12"
fd_stop sink1 10 || true
frames=$(grep -c '^frame ' "$FD_TMP/sink1.out" || true)
((frames == 12)) || fd_fail "the worker got $frames frames, not 12"
grep -q 'processed 12, errors 0' "$FD_TMP/sink1.err" || fd_fail "the worker: $(tail -n 1 "$FD_TMP/sink1.err")"
counters=$(grep '^health_counters service=acquisition ' "$FD_TMP/sink1.out" | tail -n 1)
fd_log "$counters"
c() { acq_health_counter "$FD_TMP/sink1.out" "$1"; }
# One buffer per trigger: 12 triggers, 12 completed (a frame flushed as stale would also show up here).
[[ $(c camera_completed) -eq 12 && $(c camera_failures) -eq 0 && $(c camera_underruns) -eq 0 &&
   $(c camera_timeouts) -eq 0 && $(c camera_incomplete) -eq 0 && $(c camera_dropped) -eq 0 &&
   $(c camera_missing_packets) -eq 0 && $(c camera_losses) -eq 0 && $(c sweeps_completed) -eq 3 ]] ||
  fd_fail "counters: $counters"
summary=$(grep ' sweeps complete, ' "$FD_TMP/acquisition.err")
grep -q 'camera losses 0, reopens 0; stream completed 12, failures 0, underruns 0' <<<"$summary" ||
  fd_fail "summary: $summary"
fd_log "PASS"
