#!/usr/bin/env bash
# Time to FAULT when the vehicle goes silent while depth keeps coming: the VehicleState source (fake_camera, which
# publishes the scene's speed at 20 Hz) is killed; brake_monitor's own vehicle timeout raises FAULT from its timer
# (VehicleState has no DDS deadline to rely on), not at the next map.
source "$(dirname "$0")/lib.sh"
source "$(dirname "$0")/brake_lib.sh"
fd_init "$@"
# Maps far apart (one sweep every ~4 s: deadline 8 s, depth_fit waits 10 s for a sweep), so a FAULT that came with
# a map would come late.
brake_setup -e 's/^(  depth_deadline_s:) [0-9.]+/\1 8.0/' -e 's/^(  sweep_timeout_s:) [0-9.]+/\1 10.0/'
TIMEOUT_S=$(brake_key "$CONFIG" vehicle_timeout_s)

brake_render "$FD_TMP/sweep" 0.8 20
fd_start fake_camera "$FD_BUILD/tools/fake_camera/fake_camera" --config "$CONFIG"
fd_wait_line "$FD_TMP/fake_camera.out" '^ready ' 30 >/dev/null || fd_fail "fake_camera not ready"
brake_start_depth "$CONFIG"
fd_start replay "$CLI" replay "$FD_TMP/sweep/sweep.yaml" --workers 1 --sweeps 400 --rate 5 --wait 0
fd_wait_line "$FD_TMP/brake.out" '^sweep ([2-9]|[1-9][0-9]+) .*(CLEAR|WARN|BRAKE)  ' 60 >/dev/null || fd_fail "no decisions"

brake_time_to_fault "vehicle silent" "$(awk -v d="$TIMEOUT_S" 'BEGIN { printf "%d", d + 5 }')" \
  'no VehicleState within' fd_kill9 fake_camera
[[ $FAULT_LINE == "after sweep"* ]] || fd_fail "the FAULT came with a map, not from the timer: $FAULT_LINE"
brake_assert_within "vehicle silent" "$TIMEOUT_S" 1.0
fd_stop replay || fd_fail "replay did not exit cleanly"
brake_stop_depth
fd_log "PASS"
