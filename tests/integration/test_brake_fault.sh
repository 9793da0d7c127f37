#!/usr/bin/env bash
# Time to FAULT when depth_fit is killed: raised by brake_monitor's timer (no sample arrives to trigger it) at the
# depth deadline, or earlier by DDS (the DepthMap writer's 1 s liveliness lease lost); back to normal decisions once
# a new depth_fit publishes maps again.
source "$(dirname "$0")/lib.sh"
source "$(dirname "$0")/pipeline_lib.sh"
source "$(dirname "$0")/brake_lib.sh"
fd_init "$@"
CLI=$FD_BUILD/tools/focusdepth/focusdepth
CONFIG=$FD_TMP/deploy.yaml
brake_deployment "$CONFIG"
DEADLINE_S=$(brake_key "$CONFIG" depth_deadline_s)
[[ -n $DEADLINE_S ]] || fd_fail "no brake_monitor.depth_deadline_s in $CONFIG"

"$CLI" render "$FD_SOURCE/deploy/scenes/approaching_obstacle.yaml" -o "$FD_TMP/sweep" --plan depth_of_field \
  --frames 20 --time 0.8 >/dev/null || fd_fail "render failed"
brake_start_depth "$CONFIG"
# About 3 sweeps a second, for longer than the test needs; the report at the end is not waited for.
fd_start replay "$CLI" replay "$FD_TMP/sweep/sweep.yaml" --workers 1 --sweeps 400 --rate 60 --vehicle-speed 3 \
  --wait 0
fd_wait_line "$FD_TMP/brake.out" '^sweep 3 .*(CLEAR|WARN|BRAKE)  ' 60 >/dev/null || fd_fail "no decisions"

# The deadline runs from the last map, which came before the kill.
brake_time_to_fault "depth_fit killed" "$(awk -v d="$DEADLINE_S" 'BEGIN { printf "%d", d + 5 }')" \
  'no DepthMap within|DepthMap deadline|liveliness' fd_kill9 depth_fit
brake_assert_within "depth_fit killed" "$DEADLINE_S" 1.0

# Maps return → decisions return.
lines_before=$(fd_lines "$FD_TMP/brake.out")
fd_start depth_fit2 "$FD_BUILD/services/depth_fit/depth_fit" --config "$CONFIG"
fd_wait_line_after "$FD_TMP/brake.out" "$lines_before" '^sweep [0-9]+ .*(CLEAR|WARN|BRAKE)  ' 30 >/dev/null \
  || fd_fail "no decision after depth_fit came back"
fd_log "recovered: $(tail -n 1 "$FD_TMP/brake.out")"
fd_stop replay || fd_fail "replay did not exit cleanly"
fd_stop brake || fd_fail "brake_monitor did not exit cleanly"
fd_stop depth_fit2 || fd_fail "depth_fit did not exit cleanly"
fd_stop fm0 || fd_fail "focus_measure did not exit cleanly"
fd_log "PASS"
