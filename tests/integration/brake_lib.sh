#!/usr/bin/env bash
# Helpers of the test_brake_*.sh scripts, on top of lib.sh (source it first) and pipeline_lib.sh (sourced here).
source "$FD_LIB_DIR/pipeline_lib.sh"

# brake_deployment OUT [SED_ARGS…]: deploy/config/local.yaml for a brake test (fd_local_deployment), its scene path
# made absolute, and max_capture_age_s generous: this machine's sweeps take about a second idle and several under the
# load of a shared 2-core machine, which the production value (1 s) is not meant for. SED_ARGS edit it further.
brake_deployment() {
  local out=$1; shift
  fd_local_deployment "$out" -e "s|^(  file:) \.\./scenes/|\1 $FD_SOURCE/deploy/scenes/|" \
    -e 's/^(  max_capture_age_s:) [0-9.]+/\1 10.0/' "$@"
}

# brake_setup [SED_ARGS…]: after fd_init: CLI (the focusdepth tool) and CONFIG ($FD_TMP/deploy.yaml, made by
# brake_deployment with SED_ARGS).
brake_setup() {
  CLI=$FD_BUILD/tools/focusdepth/focusdepth
  CONFIG=$FD_TMP/deploy.yaml
  brake_deployment "$CONFIG" "$@"
}

# brake_render DIR TIME FRAMES: approaching_obstacle.yaml at scene time TIME, FRAMES depth-of-field planes, in DIR.
brake_render() {
  "$FD_BUILD/tools/focusdepth/focusdepth" render "$FD_SOURCE/deploy/scenes/approaching_obstacle.yaml" -o "$1" \
    --plan depth_of_field --frames "$3" --time "$2" >/dev/null || fd_fail "render at t=$2 failed"
}

# brake_stop_depth [DEPTH_FIT_NAME]: stops brake_monitor, depth_fit and fm0; fails unless each exits cleanly.
brake_stop_depth() {
  local name
  for name in brake "${1:-depth_fit}" fm0; do fd_stop "$name" || fd_fail "$name did not exit cleanly"; done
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

# brake_depth_loop: the sweep in $FD_TMP/sweep replayed through brake_start_depth's services about 3 times a second
# (longer than a test needs; its report at the end is not waited for), the vehicle at 3 m/s; waits for 3 decisions.
brake_depth_loop() {
  brake_render "$FD_TMP/sweep" 0.8 20
  brake_start_depth "$CONFIG"
  fd_start replay "$CLI" replay "$FD_TMP/sweep/sweep.yaml" --workers 1 --sweeps 400 --rate 60 --vehicle-speed 3 --discovery-timeout 60 \
    --wait 0
  fd_wait_line "$FD_TMP/brake.out" '^sweep ([3-9]|[1-9][0-9]+) .*(CLEAR|WARN|BRAKE)  ' 120 >/dev/null || fd_fail "no decisions"
}

# brake_depth_fault WHAT CMD…: brake_time_to_fault for depth going missing (the depth deadline, the DDS deadline or
# the lease), asserted within depth_deadline_s plus 1 s of slack.
brake_depth_fault() {
  local what=$1 deadline
  shift
  deadline=$(brake_key "$CONFIG" depth_deadline_s)
  brake_time_to_fault "$what" "$(awk -v d="$deadline" 'BEGIN { printf "%d", d + 5 }')" \
    'no DepthMap within|DepthMap deadline|liveliness' "$@"
  brake_assert_within "$what" "$deadline" 1.0
}

# brake_time_to_fault WHAT TIMEOUT_S REGEX CMD…: runs CMD (the fault), waits up to TIMEOUT_S for brake_monitor's
# first FAULT line after it and checks that it matches REGEX. Sets FAULT_S (seconds from CMD to the line) and
# FAULT_LINE; logs both.
brake_time_to_fault() {
  local what=$1 timeout=$2 regex=$3; shift 3
  local before t0 t1
  before=$(fd_lines "$FD_TMP/brake.out")
  t0=$(date +%s.%N)
  "$@" &  # in the background: the clean-up after a kill (shm segments) is not part of the time measured
  local cmd=$!
  FAULT_LINE=$(fd_wait_line_after "$FD_TMP/brake.out" "$before" '  FAULT  ' "$timeout") ||
    fd_fail "$what: no FAULT within $timeout s"
  t1=$(date +%s.%N)
  wait "$cmd" || true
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
