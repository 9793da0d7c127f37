#!/usr/bin/env bash
# Time to FAULT when depth_fit hangs (SIGSTOP: the process is there, its DDS entities matched, nothing comes): the
# depth deadline from brake_monitor's timer, or the DepthMap writer's liveliness lease lost (the stopped process no
# longer asserts it), whichever is first. SIGCONT: decisions resume.
source "$(dirname "$0")/lib.sh"
source "$(dirname "$0")/brake_lib.sh"
fd_init "$@"
brake_setup
brake_depth_loop
brake_depth_fault "depth_fit hung" kill -STOP "$(fd_pid depth_fit)"

lines_before=$(fd_lines "$FD_TMP/brake.out")
kill -CONT "$(fd_pid depth_fit)"
fd_wait_line_after "$FD_TMP/brake.out" "$lines_before" '^sweep [0-9]+ .*(CLEAR|WARN|BRAKE)  ' 60 >/dev/null \
  || fd_fail "no decision after depth_fit resumed"
fd_log "resumed: $(tail -n 1 "$FD_TMP/brake.out")"
fd_stop replay || fd_fail "replay did not exit cleanly"
brake_stop_depth
fd_log "PASS"
