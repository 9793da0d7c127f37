#!/usr/bin/env bash
# FAULT within the deadline when depth_fit dies, raised by brake_monitor's timer (no sample arrives to trigger it),
# and back to normal decisions once a new depth_fit publishes maps again.
source "$(dirname "$0")/lib.sh"
source "$(dirname "$0")/pipeline_lib.sh"
fd_init "$@"
CLI=$FD_BUILD/tools/focusdepth/focusdepth
CONFIG=$FD_SOURCE/deploy/config/local.yaml
DEADLINE_S=$(sed -nE 's/^  depth_deadline_s: *([0-9.]+).*/\1/p' "$CONFIG")
[[ -n $DEADLINE_S ]] || fd_fail "no brake_monitor.depth_deadline_s in $CONFIG"

"$CLI" render "$FD_SOURCE/deploy/scenes/approaching_obstacle.yaml" -o "$FD_TMP/sweep" --plan depth_of_field \
  --frames 20 --time 0.8 >/dev/null || fd_fail "render failed"
fd_start fm0 "$FD_BUILD/services/focus_measure/focus_measure" --config "$CONFIG" --worker-id 0
fd_start depth_fit "$FD_BUILD/services/depth_fit/depth_fit" --config "$CONFIG"
fd_start brake "$FD_BUILD/services/brake_monitor/brake_monitor" --config "$CONFIG"
# About 3 sweeps a second, for longer than the test needs; the report at the end is not waited for.
fd_start replay "$CLI" replay "$FD_TMP/sweep/sweep.yaml" --workers 1 --sweeps 400 --rate 60 --vehicle-speed 3 \
  --wait 0
fd_wait_line "$FD_TMP/brake.out" '^sweep 3 .*(CLEAR|WARN|BRAKE)  ' 30 >/dev/null || fd_fail "no decisions"

lines_before=$(fd_lines "$FD_TMP/brake.out")
killed_at=$(date +%s.%N)
fd_kill9 depth_fit
fault=$(fd_wait_line_after "$FD_TMP/brake.out" "$lines_before" 'FAULT' "$(awk -v d="$DEADLINE_S" 'BEGIN { printf "%d", d + 3 }')") \
  || fd_fail "no FAULT within $DEADLINE_S s + 3 s of killing depth_fit"
seen_at=$(date +%s.%N)
elapsed=$(awk -v a="$killed_at" -v b="$seen_at" 'BEGIN { printf "%.2f", b - a }')
fd_log "FAULT ${elapsed} s after depth_fit was killed (deadline $DEADLINE_S s): $fault"
# The deadline runs from the last map, which came before the kill: FAULT no later than deadline + scheduling slack.
awk -v e="$elapsed" -v d="$DEADLINE_S" 'BEGIN { exit !(e <= d + 0.75) }' || fd_fail "FAULT late: ${elapsed} s"
grep -q "no DepthMap within" <<<"$fault" || fd_fail "FAULT without its reason: $fault"

# Maps return → decisions return.
lines_before=$(fd_lines "$FD_TMP/brake.out")
fd_start depth_fit2 "$FD_BUILD/services/depth_fit/depth_fit" --config "$CONFIG"
fd_wait_line_after "$FD_TMP/brake.out" "$lines_before" '^sweep [0-9]+ .*(CLEAR|WARN|BRAKE)  ' 20 >/dev/null \
  || fd_fail "no decision after depth_fit came back"
fd_log "recovered: $(tail -n 1 "$FD_TMP/brake.out")"
fd_stop replay || fd_fail "replay did not exit cleanly"
fd_stop brake || fd_fail "brake_monitor did not exit cleanly"
fd_stop depth_fit2 || fd_fail "depth_fit did not exit cleanly"
fd_stop fm0 || fd_fail "focus_measure did not exit cleanly"
fd_log "PASS"
