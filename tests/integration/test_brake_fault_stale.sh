#!/usr/bin/env bash
# Time to FAULT when depth is slow: maps keep coming, on time by arrival, but made from old frames (replay
# --frame-age: each frame stamped that long before it is sent, as frames reaching the host late). brake_monitor
# judges a map by its capture time (stamp_ns - latency_s): the first such map is FAULT on arrival, and so is every
# one after it — no decision is ever made on them.
source "$(dirname "$0")/lib.sh"
source "$(dirname "$0")/brake_lib.sh"
fd_init "$@"
brake_setup
MAX_AGE_S=$(brake_key "$CONFIG" max_capture_age_s)
AGE_S=$(awk -v m="$MAX_AGE_S" 'BEGIN { printf "%g", m + 2 }')

brake_render "$FD_TMP/sweep" 0.8 20
brake_start_depth "$CONFIG"
"$CLI" replay "$FD_TMP/sweep/sweep.yaml" --workers 1 --sweeps 2 --vehicle-speed 3 --require-complete \
  >"$FD_TMP/fresh.out" 2>"$FD_TMP/fresh.err" || { cat "$FD_TMP/fresh.err" >&2; fd_fail "fresh replay"; }
fd_wait_line "$FD_TMP/brake.out" '^sweep 2 .*(CLEAR|WARN|BRAKE)  ' 30 >/dev/null || fd_fail "no decision on fresh maps"

# The same sweeps, each frame stamped AGE_S old: maps arrive as often as before.
before=$(fd_lines "$FD_TMP/brake.out")
t0=$(date +%s.%N)
fd_start stale "$CLI" replay "$FD_TMP/sweep/sweep.yaml" --workers 1 --sweeps 4 --first-sweep-id 11 \
  --vehicle-speed 3 --frame-age "$AGE_S" --require-complete
line=$(fd_wait_line_after "$FD_TMP/brake.out" "$before" '^sweep 11 ' 60) || fd_fail "no decision for sweep 11"
FAULT_S=$(awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN { printf "%.2f", b - a }')
fd_log "first stale map decided ${FAULT_S} s after its replay started: $line"
[[ $line == *"  FAULT  "*"captured "* ]] || fd_fail "a map captured ${AGE_S} s ago was not FAULT: $line"
fd_wait_line_after "$FD_TMP/brake.out" "$before" '^sweep 14 ' 60 >/dev/null || fd_fail "no decision for sweep 14"
grep -E '^sweep 1[1-4] ' "$FD_TMP/brake.out" >&2
if grep -E '^sweep 1[1-4] ' "$FD_TMP/brake.out" | grep -Eq '  (CLEAR|WARN|BRAKE)  '; then
  fd_fail "a decision was made on a stale map"
fi
fd_log "depth slow: FAULT at the first stale map's arrival (0 s after it: judged on arrival, not by a timer)"
fd_stop stale || fd_fail "stale replay failed (maps incomplete?)"
brake_stop_depth
fd_log "PASS"
