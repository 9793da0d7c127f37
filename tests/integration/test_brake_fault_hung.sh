#!/usr/bin/env bash
# Time to FAULT when depth_fit hangs (SIGSTOP: the process is there, its DDS entities matched, nothing comes): the
# depth deadline from brake_monitor's timer, or the DepthMap writer's liveliness lease lost (the stopped process no
# longer asserts it), whichever is first. SIGCONT: decisions resume.
source "$(dirname "$0")/lib.sh"
source "$(dirname "$0")/pipeline_lib.sh"
source "$(dirname "$0")/brake_lib.sh"
fd_init "$@"
CLI=$FD_BUILD/tools/focusdepth/focusdepth
CONFIG=$FD_TMP/deploy.yaml
brake_deployment "$CONFIG"
DEADLINE_S=$(brake_key "$CONFIG" depth_deadline_s)

"$CLI" render "$FD_SOURCE/deploy/scenes/approaching_obstacle.yaml" -o "$FD_TMP/sweep" --plan depth_of_field \
  --frames 20 --time 0.8 >/dev/null || fd_fail "render failed"
brake_start_depth "$CONFIG"
fd_start replay "$CLI" replay "$FD_TMP/sweep/sweep.yaml" --workers 1 --sweeps 400 --rate 60 --vehicle-speed 3 \
  --wait 0
fd_wait_line "$FD_TMP/brake.out" '^sweep 3 .*(CLEAR|WARN|BRAKE)  ' 60 >/dev/null || fd_fail "no decisions"

brake_time_to_fault "depth_fit hung" "$(awk -v d="$DEADLINE_S" 'BEGIN { printf "%d", d + 5 }')" \
  'no DepthMap within|DepthMap deadline|liveliness' kill -STOP "$(fd_pid depth_fit)"
brake_assert_within "depth_fit hung" "$DEADLINE_S" 1.0

lines_before=$(fd_lines "$FD_TMP/brake.out")
kill -CONT "$(fd_pid depth_fit)"
fd_wait_line_after "$FD_TMP/brake.out" "$lines_before" '^sweep [0-9]+ .*(CLEAR|WARN|BRAKE)  ' 30 >/dev/null \
  || fd_fail "no decision after depth_fit resumed"
fd_log "resumed: $(tail -n 1 "$FD_TMP/brake.out")"
fd_stop replay || fd_fail "replay did not exit cleanly"
fd_stop brake || fd_fail "brake_monitor did not exit cleanly"
fd_stop depth_fit || fd_fail "depth_fit did not exit cleanly"
fd_stop fm0 || fd_fail "focus_measure did not exit cleanly"
fd_log "PASS"
