#!/usr/bin/env bash
# tests/fuzz/run.sh BUILD_DIR SECONDS: runs every fuzz target of BUILD_DIR (the `fuzz` preset's) for SECONDS on a
# copy of its seed corpus (tests/fuzz/corpus/NAME/ is never written to), and prints one line per target:
#   fuzz: NAME EXECS execs, CRASHES crashes
# A crash's input is kept in BUILD_DIR/fuzz-artifacts/NAME/ (with the log) and the script exits 1.
set -uo pipefail
build=$(cd "${1:?usage: run.sh BUILD_DIR SECONDS}" && pwd)
seconds=${2:-60}
here=$(cd "$(dirname "$0")" && pwd)
list="$build/tests/fuzz/fuzzers.txt"
[[ -f $list ]] || { echo "fuzz: $list missing: build the fuzz preset first" >&2; exit 1; }

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failed=0
ran=0
while read -r name; do
  [[ -n $name ]] || continue
  exe="$build/tests/fuzz/fuzz_$name"
  artifacts="$build/fuzz-artifacts/$name"
  rm -rf "$artifacts"
  mkdir -p "$artifacts" "$work/$name"
  cp -r "$here/corpus/$name/." "$work/$name/"
  log="$artifacts/fuzz.log"
  # -rss_limit_mb: the services' own budgets stay well below; a sample that makes us allocate more is a finding.
  (cd "$work" && "$exe" -max_total_time="$seconds" -timeout=25 -rss_limit_mb=2048 -print_final_stats=1 \
      -artifact_prefix="$artifacts/" "$work/$name" >"$log" 2>&1)
  rc=$?
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  crashes=$(find "$artifacts" -maxdepth 1 -type f \( -name 'crash-*' -o -name 'leak-*' -o -name 'timeout-*' \
      -o -name 'oom-*' \) | wc -l)
  if ((rc != 0 && crashes == 0)); then crashes=1; fi  # died without an artifact (e.g. at start-up): see the log
  echo "fuzz: $name ${execs:-0} execs, $crashes crashes"
  if ((crashes > 0)); then
    failed=1
    echo "fuzz: $name: see $log; inputs kept in $artifacts/" >&2
    grep -m3 -E 'ERROR: |runtime error|SUMMARY' "$log" >&2 || tail -5 "$log" >&2
  else
    rm -rf "$artifacts"
  fi
  ran=$((ran + 1))
done <"$list"
((ran > 0)) || { echo "fuzz: no fuzz target in $list" >&2; exit 1; }
exit $failed
