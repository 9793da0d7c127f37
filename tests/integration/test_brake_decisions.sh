#!/usr/bin/env bash
# CLEAR → WARN → BRAKE as the obstacle of approaching_obstacle.yaml comes closer: sweeps rendered at scene times
# 0 s (12 m, beyond the sweep), 0.8 s (4 m) and 1.0 s (2 m), replayed through focus_measure → depth_fit →
# brake_monitor with the vehicle at 3 m/s (stopping distance 0.9 + 0.6 + 1 = 2.5 m, warning distance 5.5 m).
# Sweep 1 is CLEAR only because free space is seen: the obstacle and the far road, beyond the sweep, read +inf.
source "$(dirname "$0")/lib.sh"
source "$(dirname "$0")/brake_lib.sh"
fd_init "$@"
brake_setup

sweeps=()
for t in 0 0.8 1.0; do
  brake_render "$FD_TMP/t$t" "$t" 30
  sweeps+=("$FD_TMP/t$t/sweep.yaml")
done
brake_start_depth "$CONFIG"
fd_log "$(grep ready "$FD_TMP/brake.err")"
"$CLI" replay "${sweeps[@]}" --workers 1 --vehicle-speed 3 --require-complete >"$FD_TMP/replay.out" \
  2>"$FD_TMP/replay.err" || { cat "$FD_TMP/replay.err" >&2; fd_fail "replay"; }
fd_wait_line "$FD_TMP/brake.out" "^sweep 3 " 10 >/dev/null || fd_fail "no decision for sweep 3"
cat "$FD_TMP/brake.out" >&2

# "sweep N  frames …  nearest D m  ttc T s  STATE  (reason)"
state() { grep -E "^sweep $1 " "$FD_TMP/brake.out" | head -n1 | grep -oE '  (CLEAR|WARN|BRAKE|FAULT)  ' | tr -d ' '; }
nearest() { grep -E "^sweep $1 " "$FD_TMP/brake.out" | head -n1 | sed -nE 's/.*nearest ([0-9.]+) m.*/\1/p'; }
[[ $(state 1) == CLEAR ]] || fd_fail "sweep 1 (obstacle at 12 m): expected CLEAR, got $(state 1)"
free1=$(grep -E '^sweep 1 ' "$FD_TMP/brake.out" | head -n1 | sed -nE 's/.*  free ([0-9]+)%.*/\1/p')
min_free=$(awk -v f="$(brake_key "$CONFIG" min_observed_fraction)" 'BEGIN { print f * 100 }')
awk -v a="$free1" -v m="$min_free" 'BEGIN { exit !(a >= m) }' || fd_fail "sweep 1: ${free1} % free < ${min_free} %"
[[ $(state 2) == WARN ]] || fd_fail "sweep 2 (obstacle at 4 m): expected WARN, got $(state 2)"
[[ $(state 3) == BRAKE ]] || fd_fail "sweep 3 (obstacle at 2 m): expected BRAKE, got $(state 3)"
awk -v a="$(nearest 2)" -v b="$(nearest 3)" 'BEGIN { exit !(a > 3.6 && a < 4.6 && b > 1.8 && b < 2.2) }' \
  || fd_fail "nearest obstacle $(nearest 2) m / $(nearest 3) m, expected about 4 m / 2 m"
brake_stop_depth
fd_log "PASS"
