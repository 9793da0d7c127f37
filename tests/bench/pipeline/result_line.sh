#!/usr/bin/env bash
# result_line.sh: the one reader of run_throughput.sh's (and cross_host_worker.sh's) RESULT lines, for scripts
# that collect benchmark figures. Source it; parse_result_line LINE sets RESULT_<KEY> for each key=value and fails
# (status 1, a message naming the key) unless the line is
#   RESULT method=M workers=W rate=R fps=F lost=L incomplete=I latency_median_ms=X latency_p95_ms=Y [key=value...]
# with those keys in that order: W, L, I counts; R "full" or a positive rate; F, X, Y non-negative numbers (X and Y
# may be nan: no sweep came back to time).
RESULT_KEYS=(method workers rate fps lost incomplete latency_median_ms latency_p95_ms)

parse_result_line() {
  local line=$1 field key value i=0
  local -a fields
  read -r -a fields <<<"$line"
  [[ ${fields[0]:-} == RESULT ]] || { echo "not a RESULT line: '$line'" >&2; return 1; }
  for field in "${fields[@]:1}"; do
    [[ $field == *=* ]] || { echo "RESULT field '$field' is not key=value: '$line'" >&2; return 1; }
    key=${field%%=*}
    value=${field#*=}
    if ((i < ${#RESULT_KEYS[@]})); then
      [[ $key == "${RESULT_KEYS[i]}" ]] || { echo "RESULT key $((i + 1)) is '$key', not ${RESULT_KEYS[i]}: '$line'" >&2; return 1; }
    fi
    _result_value_ok "$key" "$value" || { echo "RESULT $key='$value' is not valid: '$line'" >&2; return 1; }
    printf -v "RESULT_${key^^}" '%s' "$value"
    i=$((i + 1))
  done
  ((i >= ${#RESULT_KEYS[@]})) || { echo "RESULT line lacks ${RESULT_KEYS[i]}: '$line'" >&2; return 1; }
}

_result_value_ok() {
  local number='^[0-9]+(\.[0-9]+)?$'
  case $1 in
    method) [[ $2 =~ ^[a-z_]+$ ]] ;;
    workers | lost | incomplete) [[ $2 =~ ^[0-9]+$ ]] ;;
    rate) [[ $2 == full || ($2 =~ $number && $2 != 0) ]] ;;
    fps) [[ $2 =~ $number ]] ;;
    latency_median_ms | latency_p95_ms) [[ $2 =~ $number || $2 == nan ]] ;;
    *) [[ -n $2 ]] ;;
  esac
}
