#!/usr/bin/env bash
# run.sh BUILD_DIR: every Google Benchmark binary the build made (bench_*), then the pipeline throughput script.
# What `make bench` runs; never part of the tests (timings on shared machines are not pass/fail).
set -uo pipefail
BUILD=$(cd "${1:?usage: run.sh BUILD_DIR}" && pwd)
SOURCE=$(cd "$(dirname "$0")/../.." && pwd)
status=0
for bench in "$BUILD"/tests/bench/bench_*; do
  [[ -x $bench ]] || continue
  echo "=== $(basename "$bench")"
  "$bench" || status=1
done
echo "=== pipeline throughput"
bash "$SOURCE/tests/bench/pipeline/run_throughput.sh" "$BUILD" "$SOURCE" || status=1
exit $status
