#!/usr/bin/env bash
# Time to FAULT when depth_fit is killed: raised by brake_monitor's timer (no sample arrives to trigger it) at the
# depth deadline, or earlier by DDS (the DepthMap writer's 1 s liveliness lease lost); back to normal decisions once
# a new depth_fit publishes maps again.
source "$(dirname "$0")/lib.sh"
source "$(dirname "$0")/brake_lib.sh"
fd_init "$@"
brake_setup
brake_depth_loop
brake_depth_fault "depth_fit killed" fd_kill9 depth_fit

# Maps return → decisions return. Up to 120 s: secured, the new depth_fit (same identity) must authenticate with every
# participant again, and under load that took over 30 s once (fresh-clone run of the full suite) and over 60 s at a
# load of 16 (the suite beside two CPU burners and four builds).
lines_before=$(fd_lines "$FD_TMP/brake.out")
fd_start depth_fit2 "$FD_BUILD/services/depth_fit/depth_fit" --config "$CONFIG"
fd_wait_line_after "$FD_TMP/brake.out" "$lines_before" '^sweep [0-9]+ .*(CLEAR|WARN|BRAKE)  ' 120 >/dev/null \
  || fd_fail "no decision after depth_fit came back"
fd_log "recovered: $(tail -n 1 "$FD_TMP/brake.out")"
fd_stop replay || fd_fail "replay did not exit cleanly"
brake_stop_depth depth_fit2
fd_log "PASS"
