#!/usr/bin/env bash
# Time to FAULT when acquisition is killed mid-sweep (the live pipeline: lens_emulator, lens_control, fake_camera,
# acquisition, a focus worker, depth_fit, brake_monitor). depth_fit finishes the cut sweep after its sweep_timeout_s
# as an incomplete map; with fewer than min_frames_fraction of its planes that map is FAULT itself, otherwise it is
# judged (never CLEAR) and re-arms the depth deadline once more. So the bound is sweep_timeout_s + depth_deadline_s
# after the kill.
source "$(dirname "$0")/lib.sh"
source "$(dirname "$0")/pipeline_lib.sh"
source "$(dirname "$0")/brake_lib.sh"
source "$(dirname "$0")/acquisition_setup.sh"
fd_init "$@"
acq_deployment 15 "sweeps: 0"
DEADLINE_S=6.0
SWEEP_TIMEOUT_S=2.0
cat >>"$FD_TMP/deploy.yaml" <<YAML
depth_fit:
  threshold: fixed:0.3
  sweep_timeout_s: $SWEEP_TIMEOUT_S
brake_monitor:
  depth_deadline_s: $DEADLINE_S
  startup_grace_s: 60.0
  max_capture_age_s: 10.0
YAML
acq_start_lens
acq_start_camera
brake_start_depth "$FD_TMP/deploy.yaml"
fd_start acquisition "$FD_BUILD/services/acquisition/acquisition" --config "$FD_TMP/deploy.yaml"
fd_wait_line "$FD_TMP/brake.out" '^sweep 2 .*(CLEAR|WARN|BRAKE)  ' 120 >/dev/null || fd_fail "no decisions"
# Sweeps run back to back: whenever the kill comes, one is under way. Wait for its first plane to be sure.
fd_wait_line "$FD_TMP/acquisition.err" 'sweep 3|plane' 30 >/dev/null || true
sleep 0.3

brake_time_to_fault "acquisition killed" 30 'no DepthMap within|DepthMap deadline|planes' fd_kill9 acquisition
grep -E '^sweep [0-9]+ .*INCOMPLETE' "$FD_TMP/brake.out" | tail -n 1 >&2 || true
brake_assert_within "acquisition killed" "$(awk -v a="$SWEEP_TIMEOUT_S" -v b="$DEADLINE_S" 'BEGIN { print a + b }')" 2.0
fd_stop brake || fd_fail "brake_monitor did not exit cleanly"
fd_stop depth_fit || fd_fail "depth_fit did not exit cleanly"
fd_stop fm0 || fd_fail "focus_measure did not exit cleanly"
fd_log "PASS"
