#!/usr/bin/env bash
# Time to FAULT when acquisition is killed mid-sweep (the live pipeline: lens_emulator, lens_control, fake_camera,
# acquisition, a focus worker, depth_fit, brake_monitor). depth_fit finishes the cut sweep after its sweep_timeout_s
# as an incomplete map; with fewer than min_frames_fraction of its planes that map is FAULT itself, otherwise it is
# judged (never CLEAR) and re-arms the depth deadline once more. So the bound is sweep_timeout_s + depth_deadline_s
# after the kill.
source "$(dirname "$0")/lib.sh"
source "$(dirname "$0")/brake_lib.sh"
source "$(dirname "$0")/acquisition_setup.sh"
fd_init "$@"
acq_deployment 15 "sweeps: 0"
DEADLINE_S=6.0
SWEEP_TIMEOUT_S=4.0  # 2 s: at load 17 a sweep's first measure came later and every sweep was cut
cat >>"$FD_TMP/deploy.yaml" <<YAML
focus:
  first_level: auto
focus_measure:
  status_period_s: 0.1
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
fd_wait_line "$FD_TMP/brake.out" '^sweep ([2-9]|[1-9][0-9]+) .*(CLEAR|WARN|BRAKE)  ' 120 >/dev/null || fd_fail "no decisions"
# Killed just after acquisition reports sweep 3's frames (sweep_interval_ms 0, sweeps: 0 so it runs until killed).
# The kill usually cuts a later sweep: its map, finished by depth_fit's sweep timeout, is FAULT by itself (too few
# planes, none, or none with a depth); when no plane of the cut sweep reached depth_fit, the FAULT is the depth deadline's.
fd_wait_line "$FD_TMP/acquisition.out" '^sweep 3: ' 60 >/dev/null || fd_fail "acquisition did not finish sweep 3"
sleep 0.4

brake_time_to_fault "acquisition killed" 30 'no DepthMap within|DepthMap deadline|planes|no depth values|has no frames' fd_kill9 acquisition
sleep "$SWEEP_TIMEOUT_S"
cut=$(grep -E '^sweep [0-9]+ .* INCOMPLETE ' "$FD_TMP/brake.out" | tail -n 1 || true)
fd_log "the cut sweep's map: ${cut:-none (no plane of the cut sweep reached depth_fit)}"
[[ $cut != *"  CLEAR  "* ]] || fd_fail "the cut sweep's map gave CLEAR: $cut"
brake_assert_within "acquisition killed" "$(awk -v a="$SWEEP_TIMEOUT_S" -v b="$DEADLINE_S" 'BEGIN { print a + b }')" 2.0
brake_stop_depth
fd_log "PASS"
