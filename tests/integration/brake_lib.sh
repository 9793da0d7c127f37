#!/usr/bin/env bash
# Helpers of the test_brake_*.sh scripts, on top of lib.sh and pipeline_lib.sh (source those first).

# brake_deployment OUT [SED_ARGS…]: deploy/config/local.yaml for a brake test (fd_local_deployment), its scene path
# made absolute, and max_capture_age_s generous: this machine's sweeps take about a second idle and several under the
# load of a shared 2-core machine, which the production value (1 s) is not meant for. SED_ARGS edit it further.
brake_deployment() {
  local out=$1; shift
  fd_local_deployment "$out" -e "s|^(  file:) \.\./scenes/|\1 $FD_SOURCE/deploy/scenes/|" \
    -e 's/^(  max_capture_age_s:) [0-9.]+/\1 10.0/' "$@"
}

# brake_key CONFIG KEY: the value of brake_monitor's KEY in CONFIG.
brake_key() { sed -nE "/^brake_monitor:/,/^[a-z]/s/^  $2: *([-0-9.]+).*/\1/p" "$1"; }

# brake_start_depth CONFIG: one focus worker, depth_fit and brake_monitor; waits for brake_monitor's ready line.
brake_start_depth() {
  fd_start fm0 "$FD_BUILD/services/focus_measure/focus_measure" --config "$1" --worker-id 0
  fd_start depth_fit "$FD_BUILD/services/depth_fit/depth_fit" --config "$1"
  fd_start brake "$FD_BUILD/services/brake_monitor/brake_monitor" --config "$1"
  fd_wait_line "$FD_TMP/brake.err" "ready" 30 >/dev/null || fd_fail "brake_monitor did not start"
}

# brake_time_to_fault WHAT TIMEOUT_S REGEX CMD…: runs CMD (the fault), waits up to TIMEOUT_S for brake_monitor's
# first FAULT line after it and checks that it matches REGEX. Sets FAULT_S (seconds from CMD to the line) and
# FAULT_LINE; logs both.
brake_time_to_fault() {
  local what=$1 timeout=$2 regex=$3; shift 3
  local before t0 t1
  before=$(fd_lines "$FD_TMP/brake.out")
  t0=$(date +%s.%N)
  "$@"
  FAULT_LINE=$(fd_wait_line_after "$FD_TMP/brake.out" "$before" '  FAULT  ' "$timeout") ||
    fd_fail "$what: no FAULT within $timeout s"
  t1=$(date +%s.%N)
  FAULT_S=$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.2f", b - a }')
  fd_log "$what: FAULT after ${FAULT_S} s: $FAULT_LINE"
  grep -Eq -- "$regex" <<<"$FAULT_LINE" || fd_fail "$what: FAULT without the expected reason /$regex/: $FAULT_LINE"
}

# brake_assert_within WHAT BOUND_S SLACK_S: FAULT_S <= BOUND_S + SLACK_S, the rule's bound plus what scheduling on a
# busy machine may add (the timer's period is 20 ms; the slack is for the processes being starved of the CPU).
brake_assert_within() {
  awk -v e="$FAULT_S" -v b="$2" -v s="$3" 'BEGIN { exit !(e <= b + s) }' ||
    fd_fail "$1: FAULT after $FAULT_S s, bound $2 s + $3 s slack"
  fd_log "$1: time to FAULT ${FAULT_S} s (bound $2 s + $3 s slack)"
}
