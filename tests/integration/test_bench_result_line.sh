#!/usr/bin/env bash
# The pipeline benchmark says what it measured: a short run_throughput.sh (2 sweeps, heisenberg, 1 worker at full
# speed and paced at 300 frames/s, no security, no stage benchmarks) prints one RESULT line per run, which
# result_line.sh's parser reads back with the run's method, workers and rate. Speed is not asserted (a loaded
# machine), only that frames went through and the figures are numbers. The parser must refuse malformed lines.
FD_SECURITY=off
source "$(dirname "$0")/lib.sh"
fd_init "$@"
source "$FD_SOURCE/tests/bench/pipeline/result_line.sh"

# The parser refuses what is not a RESULT line of the documented form.
good="RESULT method=heisenberg workers=2 rate=751 fps=700.5 lost=0 incomplete=0 latency_median_ms=4.20 latency_p95_ms=nan"
parse_result_line "$good" || fd_fail "a well-formed line was refused"
[[ $RESULT_METHOD == heisenberg && $RESULT_RATE == 751 && $RESULT_FPS == 700.5 && $RESULT_LATENCY_P95_MS == nan ]] ||
  fd_fail "parsed values differ from the line's"
for bad in "${good/RESULT /RESULTS }" "${good/workers=2/workers=two}" "${good/ rate=751 / }" \
           "${good/fps=700.5 lost=0/lost=0 fps=700.5}" "${good/rate=751/rate=0}" "${good% latency_p95_ms=nan}" \
           "${good/lost=0/lost=-1}" "$good extra"; do
  parse_result_line "$bad" 2>/dev/null && fd_fail "a malformed line was accepted: $bad"
done

PACED_WORKERS=1 PACED_RATE=300 METHODS=heisenberg WORKERS=1 SECURITY=off PROFILES=local STAGES=0 \
  bash "$FD_SOURCE/tests/bench/pipeline/run_throughput.sh" "$FD_BUILD" "$FD_SOURCE" 2 >"$FD_TMP/bench.out" 2>&1 ||
  { cat "$FD_TMP/bench.out" >&2; fd_fail "run_throughput.sh failed"; }
cat "$FD_TMP/bench.out" >&2
mapfile -t lines < <(grep '^RESULT ' "$FD_TMP/bench.out")
((${#lines[@]} == 2)) || fd_fail "${#lines[@]} RESULT lines, not 2 (full speed and paced)"
rates=()
for line in "${lines[@]}"; do
  parse_result_line "$line" || fd_fail "unreadable RESULT line"
  [[ $RESULT_METHOD == heisenberg && $RESULT_WORKERS == 1 ]] || fd_fail "method/workers not the run's: $line"
  [[ $RESULT_PROFILE == local && $RESULT_SECURITY == off ]] || fd_fail "profile/security not the run's: $line"
  awk -v f="$RESULT_FPS" 'BEGIN { exit !(f > 0) }' || fd_fail "no frames/s measured: $line"
  [[ $RESULT_LATENCY_MEDIAN_MS != nan ]] || fd_fail "no sweep came back: $line"
  rates+=("$RESULT_RATE")
done
[[ "${rates[*]}" == "full 300" ]] || fd_fail "rates ${rates[*]}, not 'full 300'"
fd_log "PASS"
