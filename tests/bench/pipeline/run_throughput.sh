#!/usr/bin/env bash
# run_throughput.sh BUILD_DIR SOURCE_DIR [SWEEPS]: pre-rendered 640×480 sweeps replayed from memory at full speed
# through focus_measure → depth_fit, with 1 and 2 workers, inside a loopback-only network namespace. Reports
# frames/s, frames lost and the latency last frame → DepthMap (median, p95), against the goal of 751 frames/s,
# none lost, ≤ 5 ms. Then where the time goes: the per-frame cost of each stage on its own.
set -euo pipefail
if [[ "${FOCUSDEPTH_IN_NETNS:-}" != 1 ]]; then
  exec "$(dirname "$0")/../../integration/in_loopback_netns.sh" bash "$0" "$@"
fi
BUILD=$(cd "$1" && pwd)
SOURCE=$(cd "$2" && pwd)
SWEEPS=${3:-20}
CLI=$BUILD/tools/focusdepth/focusdepth
TMP=$(mktemp -d "${TMPDIR:-/tmp}/fd_bench_pipeline.XXXXXX")
export FOCUSDEPTH_DDS_DOMAIN=$((100 + RANDOM % 120))
PIDS=()
cleanup() {
  local p
  for p in "${PIDS[@]}"; do kill -TERM "$p" 2>/dev/null || true; done
  for p in "${PIDS[@]}"; do wait "$p" 2>/dev/null || true; done
  [[ -n ${FD_KEEP_TMP:-} ]] && echo "kept $TMP" || rm -rf "$TMP"
}
trap cleanup EXIT

"$CLI" render "$SOURCE/deploy/scenes/three_objects.yaml" -o "$TMP/sweep" --plan depth_of_field --frames 30 >/dev/null
echo "pipeline throughput: $SWEEPS sweeps of 30 frames 640x480 MONO8 (three_objects.yaml), replayed from memory"
echo "machine: $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg)"
# depth_fit's method: the deployment's (auto: the model fit for 30 frames) and the streaming Heisenberg argmax, each
# with 1 and 2 workers (METHODS="auto" to run one). The deployment is copied with its DDS profile path made absolute.
for method in ${METHODS:-auto heisenberg}; do
sed -E -e "s|^(  profile_file:) \.\./dds/|\1 $SOURCE/deploy/dds/|" \
  -e "/^depth_fit:/,/^[a-z]/s/^(  method:) *[a-z]+/\1 $method/" "$SOURCE/deploy/config/local.yaml" >"$TMP/deploy.yaml"
CONFIG=$TMP/deploy.yaml
for workers in 1 2; do
  PIDS=()
  for ((k = 0; k < workers; ++k)); do
    "$BUILD/services/focus_measure/focus_measure" --config "$CONFIG" --worker-id "$k" >/dev/null 2>"$TMP/fm$k.err" &
    PIDS+=("$!")
  done
  "$BUILD/services/depth_fit/depth_fit" --config "$CONFIG" >/dev/null 2>"$TMP/df.err" &
  PIDS+=("$!")
  echo "--- depth_fit method $method, $workers worker(s)"
  "$CLI" replay "$TMP/sweep/sweep.yaml" --workers "$workers" --sweeps "$SWEEPS" --window 4 --wait 10 \
    | sed 's/^replay: /  /'
  for p in "${PIDS[@]}"; do kill -TERM "$p"; done
  for p in "${PIDS[@]}"; do wait "$p" || true; done
  PIDS=()
  export FOCUSDEPTH_DDS_DOMAIN=$(((FOCUSDEPTH_DDS_DOMAIN - 99) % 120 + 100))  # a fresh domain per run
done
done
echo "--- where the time goes (each stage alone, one core)"
if [[ -x $BUILD/tests/bench/bench_focus ]]; then
  "$BUILD/tests/bench/bench_focus" --benchmark_filter='BM_Vwc_L1L2$' 2>/dev/null | grep -E '^BM_' | sed 's/^/  /' || true
fi
if [[ -x $BUILD/tests/bench/bench_depth_fit ]]; then
  "$BUILD/tests/bench/bench_depth_fit" 2>/dev/null | grep -E '^BM_' | sed 's/^/  /' || true
fi
echo "goal: 751 frames/s, no frame lost, last frame -> DepthMap <= 5 ms"
