#!/usr/bin/env bash
# A second DDS vendor against the pipeline: a Cyclone DDS peer built from idl/focusdepth.idl alone (no Fast DDS, no
# topics.hpp) reads the DepthMaps and BrakeDecisions of replay → focus_measure → depth_fit → brake_monitor over
# UDP on loopback and is the only VehicleState writer, a plain one offering no deadline. The obstacle of
# approaching_obstacle.yaml at 4 m (scene time 0.8 s) is replayed twice: at the peer's 0 m/s brake_monitor says
# CLEAR, at 3 m/s WARN (warning distance 5.5 m), so its VehicleState is matched and obeyed. Each map Cyclone
# received equals the one Fast DDS delivered to replay (size, NaN / +inf / finite cells, sum of metres), and each
# decision it received is the one brake_monitor printed. A peer using the other naming (ROS 2's) hears nothing.
# FD_INTEROP_NAMING=ros2 with FOCUSDEPTH_DDS_NAMING=ros2 runs it all under ROS 2 names (test_interop_ros2.sh).
source "$(dirname "$0")/lib.sh"
source "$(dirname "$0")/interop_lib.sh"
# The Cyclone peer joins without DDS Security (it is the third party without our certificates), so the pipeline it
# talks to runs unsecured too; the secured case is test_security_access.sh.
FD_SECURITY=off
fd_init "$@"
fd_interop_init
NAMING=${FD_INTEROP_NAMING:-native}
CLI=$FD_BUILD/tools/focusdepth/focusdepth
# The deployment with a generous max_capture_age_s: a replayed sweep takes about a second idle and several on a
# loaded 2-core machine, and this test is about what Cyclone reads, not freshness (test_brake_fault_stale's).
CONFIG=$FD_TMP/deploy.yaml
fd_local_deployment "$CONFIG" -e 's/^(  max_capture_age_s:) [0-9.]+/\1 10.0/'
grep -q '^  max_capture_age_s: 10.0' "$CONFIG" || fd_fail "deployment: max_capture_age_s not set"

"$CLI" render "$FD_SOURCE/deploy/scenes/approaching_obstacle.yaml" -o "$FD_TMP/sweep" --plan depth_of_field \
  --frames 30 --time 0.8 >/dev/null || fd_fail "render failed"
echo 0 >"$FD_TMP/speed"
fd_start peer "$PEER" --domain "$FOCUSDEPTH_DDS_DOMAIN" --naming "$NAMING" --speed-file "$FD_TMP/speed"
fd_wait_line "$FD_TMP/peer.out" "^ready" 10 >/dev/null || fd_fail "Cyclone peer did not start"
# A second peer with the other naming: it must hear nothing, so the names really are the ones switched.
OTHER=$([[ $NAMING == ros2 ]] && echo native || echo ros2)
fd_start other "$PEER" --domain "$FOCUSDEPTH_DDS_DOMAIN" --naming "$OTHER"
fd_start fm0 "$FD_BUILD/services/focus_measure/focus_measure" --config "$CONFIG" --worker-id 0
fd_start depth_fit "$FD_BUILD/services/depth_fit/depth_fit" --config "$CONFIG"
fd_start brake "$FD_BUILD/services/brake_monitor/brake_monitor" --config "$CONFIG"
fd_wait_line "$FD_TMP/brake.err" "ready" 20 >/dev/null || fd_fail "brake_monitor did not start"
# DepthMap is volatile: a map written before the peer matched depth_fit's writer is not the peer's. Cyclone learns
# of Fast DDS's endpoints up to a heartbeat period (~1 s) after the participant.
fd_wait_line "$FD_TMP/peer.out" "^matched depth" 20 >/dev/null || fd_fail "Cyclone: DepthMap writer not matched"
fd_wait_line "$FD_TMP/peer.out" "^matched brake" 20 >/dev/null || fd_fail "Cyclone: BrakeDecision writer not matched"
mkdir -p "$FD_TMP/maps"

# run SWEEP_ID SPEED EXPECTED_STATE: one replay of the sweep with the peer's VehicleState at SPEED m/s.
run() {
  local id=$1 speed=$2 want=$3 decision peer_map peer_brake
  echo "$speed" >"$FD_TMP/speed.new" && mv "$FD_TMP/speed.new" "$FD_TMP/speed"
  sleep 0.3  # a few VehicleStates at the new speed (20 Hz) before the map
  "$CLI" replay "$FD_TMP/sweep/sweep.yaml" --workers 1 --first-sweep-id "$id" --save-depth "$FD_TMP/maps" \
    --require-complete >"$FD_TMP/replay_$id.out" 2>"$FD_TMP/replay_$id.err" \
    || { cat "$FD_TMP/replay_$id.err" >&2; fd_fail "replay of sweep $id"; }
  decision=$(fd_wait_line "$FD_TMP/brake.out" "^sweep $id " 10) || fd_fail "brake_monitor: no decision for sweep $id"
  peer_map=$(fd_wait_line "$FD_TMP/peer.out" "^depth sweep=$id " 10) || fd_fail "Cyclone: no DepthMap $id"
  peer_brake=$(fd_wait_line "$FD_TMP/peer.out" "^brake sweep=$id " 10) || fd_fail "Cyclone: no BrakeDecision $id"
  fd_log "brake_monitor: $decision"
  fd_log "Cyclone: $peer_map"
  fd_log "Cyclone: $peer_brake"
  [[ $decision == *"  $want  "* ]] || fd_fail "sweep $id at $speed m/s: brake_monitor decided '$decision', want $want"
  [[ $(fd_peer_field "$peer_brake" state) == "$want" ]] || fd_fail "Cyclone got '$peer_brake', want $want"
  # The distance Cyclone received is brake_monitor's nearest obstacle (printed to 2 decimals), about 4 m.
  local nearest
  nearest=$(sed -nE 's/.*nearest ([0-9.]+) m.*/\1/p' <<<"$decision")
  awk -v a="$nearest" -v b="$(fd_peer_field "$peer_brake" distance)" \
    'BEGIN { exit !(a > 3.6 && a < 4.6 && b - a < 0.006 && a - b < 0.006) }' \
    || fd_fail "nearest $nearest m (brake_monitor) vs $(fd_peer_field "$peer_brake" distance) m (Cyclone)"
  [[ $(fd_peer_field "$peer_map" metric) == 1 ]] || fd_fail "DepthMap $id is not metric: $peer_map"
  ((10#$(fd_peer_field "$peer_map" nan) > 0 && 10#$(fd_peer_field "$peer_map" finite) > 0)) \
    || fd_fail "DepthMap $id has no NaN or no finite cell, so the check proves little: $peer_map"
  fd_check_peer_map "$peer_map" "$FD_TMP/maps/depth_$id.tiff"
}

run 1 0 CLEAR
run 2 3 WARN
if grep -Eq '^(depth|brake) ' "$FD_TMP/other.out"; then
  fd_fail "a peer with $OTHER names received: $(grep -E -m2 '^(depth|brake) ' "$FD_TMP/other.out")"
fi
fd_stop other || fd_fail "Cyclone peer ($OTHER names) did not exit cleanly"
fd_stop peer || fd_fail "Cyclone peer: bad samples or unclean exit: $(grep BAD "$FD_TMP/peer.out" | head -3)"
fd_stop brake || fd_fail "brake_monitor did not exit cleanly"
fd_stop depth_fit || fd_fail "depth_fit did not exit cleanly"
fd_stop fm0 || fd_fail "focus_measure did not exit cleanly"
fd_log "PASS ($NAMING naming)"
