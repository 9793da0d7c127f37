#!/usr/bin/env bash
# run_throughput.sh BUILD_DIR SOURCE_DIR [SWEEPS]: pre-rendered 640×480 sweeps replayed from memory at full speed
# through focus_measure → depth_fit, with 1 and 2 workers, inside a loopback-only network namespace. Reports
# frames/s, frames lost and the latency last frame → DepthMap (median, p95), against the goal of 751 frames/s,
# none lost, ≤ 5 ms. Then where the time goes: the per-frame cost of each stage on its own.
# Each run is repeated per DDS profile (PROFILES, default "local loopback": shared memory, UDP on 127.0.0.1) and
# per DDS Security mode (SECURITY, default "off on": on = the governance of focusdepth-pki, every topic
# encrypted; "signed" = FocalFrame and FocusMeasure only signed, focusdepth-pki init --sign-frames). Start-up is
# the time from launching the services to their last "ready" line; replay's wall time minus its sending time is discovery/matching plus the last maps.
# ZERO_COPY (default "off"; "off on" runs both) sets FOCUSDEPTH_DDS_ZERO_COPY: on = FocalFrame by Fast DDS data
# sharing with loans (dds: zero_copy, docs/performance.md "Zero-copy"); it needs security off.
# METHODS (default "heisenberg model") and WORKERS (default "1 2") pick the depth_fit methods and worker counts;
# every run is at full speed, and the runs with PACED_WORKERS (default "2") workers once more paced at PACED_RATE
# frames/s (default 751, the thesis camera's; PACED_RATE="" for none). WINDOW: replay's frames in flight per worker
# (default 4). STAGES=0 skips the per-stage benchmarks. WARMUP: sweeps replay sends first and leaves out of the
# figures (replay --warmup; default 3): every run starts the services afresh, and their first sweeps (and a new
# writer's) are slow in ways a long-lived deployment pays once; the RESULT line says warmup=N (0 measures them too).
# Each run ends with one line for scripts (parse_result_line in result_line.sh reads it):
#   RESULT method=M workers=W rate=R fps=F lost=L incomplete=I latency_median_ms=X latency_p95_ms=Y warmup=N
#          profile=P security=S zero_copy=Z cpu_replay_ms=A cpu_focus_measure_ms=B cpu_depth_fit_ms=C
# rate=full or the paced rate; fps: frames sent per second from the first frame to the last DepthMap; lost: frames
# the maps did not use; incomplete: sweeps without a complete map (incomplete or missing); latency: last frame of a
# sweep -> its DepthMap. Each run also prints the CPU time per frame of replay, the workers and depth_fit.
# PERF_DIR=DIR records each run with perf (linux-perf; PERF_FREQ Hz, default 999; PERF_CALL_GRAPH, default
# dwarf,16384) into DIR/<method>_w<workers>_<rate>.{services,replay}.data; perf_groups.py sums them up by process and
# function group (docs/performance.md).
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
PKI_TOOL=$SOURCE/deploy/security/focusdepth-pki
if [[ " ${SECURITY:-off on} " == *" on "* ]]; then "$PKI_TOOL" services "$TMP/pki" --workers 2 2>/dev/null; fi
if [[ " ${SECURITY:-off on} " == *" signed "* ]]; then
  "$PKI_TOOL" init "$TMP/pki_signed" --sign-frames 2>/dev/null
  "$PKI_TOOL" services "$TMP/pki_signed" --workers 2 2>/dev/null
fi
now() { date +%s.%N; }
# CPU clock ticks (user + system) of each process given, in order; of this shell's waited-for children.
service_cpu_ticks() {
  local p
  for p in "$@"; do awk '{ sub(/.*\) /, ""); printf "%d ", $12 + $13 }' "/proc/$p/stat"; done
}
children_cpu_ticks() { awk '{ sub(/.*\) /, ""); print $14 + $15 }' /proc/$$/stat; }
wait_ready() {  # wait_ready FILE...: until each has a "ready" line (30 s at most)
  local f end=$((SECONDS + 30))
  for f in "$@"; do
    until grep -q "ready" "$f" 2>/dev/null || ((SECONDS > end)); do sleep 0.01; done
  done
}
for profile in ${PROFILES:-local loopback}; do
export FOCUSDEPTH_DDS_PROFILE=$SOURCE/deploy/dds/$profile.xml  # replay too (it takes no deployment)
for security in ${SECURITY:-off on}; do
case $security in
  off) export FOCUSDEPTH_DDS_SECURITY=off; unset FOCUSDEPTH_DDS_SECURITY_DIR ;;
  on) unset FOCUSDEPTH_DDS_SECURITY; export FOCUSDEPTH_DDS_SECURITY_DIR=$TMP/pki ;;
  signed) unset FOCUSDEPTH_DDS_SECURITY; export FOCUSDEPTH_DDS_SECURITY_DIR=$TMP/pki_signed ;;
  *) echo "SECURITY: off, on or signed, not '$security'" >&2; exit 2 ;;
esac
for zero_copy in ${ZERO_COPY:-off}; do
export FOCUSDEPTH_DDS_ZERO_COPY=$zero_copy
for method in ${METHODS:-heisenberg model}; do
sed -E -e "s|^(  profile_file:) \.\./dds/local.xml|\1 $SOURCE/deploy/dds/$profile.xml|" \
  -e "/^depth_fit:/,/^[a-z]/s/^(  method:) *[a-z]+/\1 $method/" "$SOURCE/deploy/config/local.yaml" >"$TMP/deploy.yaml"
CONFIG=$TMP/deploy.yaml
for workers in ${WORKERS:-1 2}; do
rates=full
[[ " ${PACED_WORKERS-2} " == *" $workers "* && -n ${PACED_RATE-751} ]] && rates="full ${PACED_RATE-751}"
for rate in $rates; do
  rate_args=()
  [[ $rate == full ]] || rate_args=(--rate "$rate")
  PIDS=()
  started=$(now)
  logs=()
  for ((k = 0; k < workers; ++k)); do
    "$BUILD/services/focus_measure/focus_measure" --config "$CONFIG" --worker-id "$k" >/dev/null 2>"$TMP/fm$k.err" &
    PIDS+=("$!")
    logs+=("$TMP/fm$k.err")
  done
  "$BUILD/services/depth_fit/depth_fit" --config "$CONFIG" >/dev/null 2>"$TMP/df.err" &
  PIDS+=("$!")
  wait_ready "${logs[@]}" "$TMP/df.err"
  ready=$(now)
  echo "--- profile $profile, security $security, zero_copy $zero_copy, depth_fit method $method, $workers worker(s), rate $rate"
  dead=""
  for p in "${PIDS[@]}"; do kill -0 "$p" 2>/dev/null || dead=$p; done
  if [[ -n $dead ]]; then  # no RESULT line for a run that did not happen
    echo "  a service exited before the run: $(tail -q -n 1 "${logs[@]}" "$TMP/df.err" | grep -v '^warning' | head -n 1)"
    for p in "${PIDS[@]}"; do kill -TERM "$p" 2>/dev/null || true; wait "$p" 2>/dev/null || true; done
    PIDS=()
    export FOCUSDEPTH_DDS_DOMAIN=$(((FOCUSDEPTH_DDS_DOMAIN - 99) % 120 + 100))
    continue
  fi
  run_name=${method}_w${workers}_$rate
  perf_cmd=()
  if [[ -n ${PERF_DIR:-} ]]; then
    mkdir -p "$PERF_DIR"
    perf record -F "${PERF_FREQ:-999}" --call-graph "${PERF_CALL_GRAPH:-dwarf,16384}" -o "$PERF_DIR/$run_name.services.data" -p "$(IFS=,; echo "${PIDS[*]}")" \
      >/dev/null 2>"$PERF_DIR/$run_name.services.log" &
    perf_pid=$!
    perf_cmd=(perf record -F "${PERF_FREQ:-999}" --call-graph "${PERF_CALL_GRAPH:-dwarf,16384}" -o "$PERF_DIR/$run_name.replay.data" --)
  fi
  cpu_before=$(service_cpu_ticks "${PIDS[@]}")
  children_before=$(children_cpu_ticks)
  "${perf_cmd[@]}" "$CLI" replay "$TMP/sweep/sweep.yaml" --workers "$workers" --sweeps "$SWEEPS" --window "${WINDOW:-4}" --wait 10 --print-maps \
    --warmup "${WARMUP:-3}" \
    --discovery-timeout 30 "${rate_args[@]}" >"$TMP/replay.out" 2>"$TMP/replay.err" ||
    { echo "  replay failed: $(tail -n 3 "$TMP/replay.err")"; }
  done_at=$(now)
  cpu_after=$(service_cpu_ticks "${PIDS[@]}")
  children_after=$(children_cpu_ticks)
  if [[ -n ${PERF_DIR:-} ]]; then kill -INT "$perf_pid"; wait "$perf_pid" || true; fi
  # CPU time per frame sent, each process over the whole replay (discovery included): load-independent, unlike
  # frames/s. The replay's own is its share of this shell's children's CPU time.
  frames_sent=$(sed -nE 's/.* ([0-9]+) of [0-9]+ frames sent .*/\1/p' "$TMP/replay.out")
  # The warm-up's frames too: the CPU time covers them.
  [[ -n $frames_sent ]] && frames_sent=$((frames_sent * (SWEEPS + ${WARMUP:-3}) / SWEEPS))
  cpu=$(awk -v b="$cpu_before" -v a="$cpu_after" -v rb="$children_before" -v ra="$children_after" -v n="${frames_sent:-0}" \
    -v w="$workers" -v hz="$(getconf CLK_TCK)" 'BEGIN {
    if (n == 0) { print "nan nan nan"; exit }
    split(b, x, " "); split(a, y, " ")
    fm = 0; for (k = 1; k <= w; ++k) fm += y[k] - x[k]
    printf "%.3f %.3f %.3f\n", (ra - rb) * 1e3 / hz / n, fm * 1e3 / hz / n, (y[w + 1] - x[w + 1]) * 1e3 / hz / n }')
  read -r cpu_replay cpu_fm cpu_df <<<"$cpu"
  echo "  CPU per frame: replay $cpu_replay ms, focus_measure $cpu_fm ms ($workers workers), depth_fit $cpu_df ms"
  grep -v -e '^sweep ' -e '^replay: result ' "$TMP/replay.out" | sed 's/^replay: /  /' || true
  sed -nE "s/^replay: result workers=[0-9]+ rate=[^ ]+ (.*)/RESULT method=$method workers=$workers rate=$rate \1 profile=$profile security=$security/p" \
    "$TMP/replay.out" | sed "s/\$/ zero_copy=$zero_copy cpu_replay_ms=$cpu_replay cpu_focus_measure_ms=$cpu_fm cpu_depth_fit_ms=$cpu_df/"
  sent_s=$(sed -nE 's/.* sent in ([0-9.]+) s .*/\1/p' "$TMP/replay.out")
  awk -v s="$started" -v r="$ready" -v d="$done_at" -v t="${sent_s:-0}" 'BEGIN {
    printf "  start-up (launch -> ready) %.0f ms; replay wall %.2f s, of which sending %.2f s\n", (r - s) * 1e3, d - r, t }'
  for p in "${PIDS[@]}"; do kill -TERM "$p"; done
  for p in "${PIDS[@]}"; do wait "$p" || true; done
  PIDS=()
  export FOCUSDEPTH_DDS_DOMAIN=$(((FOCUSDEPTH_DDS_DOMAIN - 99) % 120 + 100))  # a fresh domain per run
done
done
done
done
done
done
unset FOCUSDEPTH_DDS_SECURITY FOCUSDEPTH_DDS_SECURITY_DIR FOCUSDEPTH_DDS_PROFILE FOCUSDEPTH_DDS_ZERO_COPY
[[ ${STAGES:-1} == 0 ]] && exit 0
echo "--- where the time goes (each stage alone, one core)"
if [[ -x $BUILD/tests/bench/bench_focus ]]; then
  "$BUILD/tests/bench/bench_focus" --benchmark_filter='BM_Vwc_L1L2$' 2>/dev/null | grep -E '^BM_' | sed 's/^/  /' || true
fi
if [[ -x $BUILD/tests/bench/bench_depth_fit ]]; then
  "$BUILD/tests/bench/bench_depth_fit" 2>/dev/null | grep -E '^BM_' | sed 's/^/  /' || true
fi
echo "goal: 751 frames/s, no frame lost, last frame -> DepthMap <= 5 ms"
