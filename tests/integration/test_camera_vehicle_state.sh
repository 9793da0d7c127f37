#!/usr/bin/env bash
# fake_camera owns the simulated world, so it publishes VehicleState: the ego vehicle closing on the scene at the
# scene's approach speed (approaching_obstacle.yaml: 10 m/s), at about vehicle_rate_hz; SIGTERM ends it cleanly.
source "$(dirname "$0")/lib.sh"
fd_init "$@"
source "$FD_LIB_DIR/acquisition_setup.sh"
acq_deployment 4
sed -i "s|three_objects.yaml|approaching_obstacle.yaml|" "$FD_TMP/deploy.yaml"
acq_start_camera
acq_start_sink sink 1 --vehicle
sleep 1.5
fd_stop fake_camera || fd_fail "fake_camera did not exit 0 on SIGTERM"
n=$(grep -c '^vehicle speed_mps=10 accel_mps2=0$' "$FD_TMP/sink.out" || true)
other=$(grep '^vehicle ' "$FD_TMP/sink.out" | grep -vc 'speed_mps=10 ' || true)
fd_log "$n VehicleState samples at 10 m/s, $other others"
((n >= 10)) || fd_fail "too few VehicleState samples ($n in 1.5 s at 20 Hz)"
((other == 0)) || fd_fail "VehicleState with another speed"
fd_log "PASS"
