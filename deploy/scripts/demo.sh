#!/usr/bin/env bash
# The DDS demo (`make demo`): the whole single-host deployment as separate processes — lens_emulator, lens_control,
# fake_camera (deploy/scenes/approaching_obstacle.yaml), acquisition, 2× focus_measure, depth_fit, brake_monitor —
# inside a loopback-only network namespace. Prints one line per sweep (sweep id, frames, latency, coverage, nearest
# obstacle, brake state), writes colour depth maps to out/demo/, stops every process after DEMO_SWEEPS sweeps (or on
# Ctrl-C) and fails unless the last decision is BRAKE: the obstacle ends inside the stopping distance.
#   deploy/scripts/demo.sh BUILD_DIR        (DEMO_SWEEPS=N to change the number of sweeps, default 10)
set -euo pipefail
[[ $# -ge 1 ]] || { echo "usage: $0 BUILD_DIR" >&2; exit 2; }
if [[ "${FOCUSDEPTH_IN_NETNS:-}" != 1 ]]; then
  flags=(-n)
  [[ $(id -u) -eq 0 ]] || flags=(-rn)
  exec unshare "${flags[@]}" -- env FOCUSDEPTH_IN_NETNS=1 bash -c 'ip link set lo up && exec "$@"' bash "$0" "$@"
fi
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
BUILD=$(cd "$1" && pwd)
SWEEPS=${DEMO_SWEEPS:-10}
OUT=$ROOT/out/demo
for exe in tools/lens_emulator/lens_emulator services/lens_control/lens_control tools/fake_camera/fake_camera \
           services/acquisition/acquisition services/focus_measure/focus_measure services/depth_fit/depth_fit \
           services/brake_monitor/brake_monitor; do
  [[ -x $BUILD/$exe ]] || { echo "$0: $BUILD/$exe is not built" >&2; exit 1; }
done
# Shared memory crosses network namespaces: a domain of our own keeps other runs on this machine apart.
export FOCUSDEPTH_DDS_DOMAIN=${FOCUSDEPTH_DDS_DOMAIN:-$((100 + RANDOM % 120))}

# The deployment is deploy/config/local.yaml (its relative paths resolve through the links), plus a 30-plane
# depth-of-field sweep when it names no sweep plan, so that a sweep takes about a second on an idle machine.
rm -rf "$OUT"
mkdir -p "$OUT/config" "$OUT/logs" "$OUT/depth"
ln -s "$ROOT/deploy/dds" "$OUT/dds"
# The scene, slowed down: at 10 m/s its obstacle goes from 12 m to 0.5 m in 1.15 s, within the first sweep of a
# shared 2-core machine (~1 s a sweep). At 2 m/s, stopping at 1.5 m, the demo shows it come into range (CLEAR),
# inside the warning distance (WARN) and inside the stopping distance (BRAKE, held while it stays there).
mkdir -p "$OUT/scenes"
sed -E 's/^(    approach_speed_mps:) [0-9.]+/\1 2.0/; s/^(    min_distance_m:) [0-9.]+/\1 1.5/' \
  "$ROOT/deploy/scenes/approaching_obstacle.yaml" >"$OUT/scenes/approaching_obstacle.yaml"
grep -q 'approach_speed_mps: 2.0' "$OUT/scenes/approaching_obstacle.yaml" || { echo "$0: scene not slowed" >&2; exit 1; }
CONFIG=$OUT/config/deploy.yaml
cp "$ROOT/deploy/config/local.yaml" "$CONFIG"
grep -q '^sweep:' "$CONFIG" || printf '\nsweep:\n  plan: depth_of_field\n  near_m: 0.5\n  far_m: 10.0\n  subsample: 30\n' >>"$CONFIG"
# This machine is shared (2 cores, other builds): rendering a frame can take ten times its idle time, so the
# demo's timeouts are generous; the production values stay in local.yaml.
sed -i -E 's/^(  timeout_ms:) [0-9]+/\1 3000/; s/^(  worker_timeout_ms:) [0-9]+/\1 5000/; s/^(  depth_deadline_s:) [0-9.]+/\1 10.0/; s/^(  sweep_timeout_s:) [0-9.]+/\1 10.0/; s/^(  max_capture_age_s:) [0-9.]+/\1 10.0/' "$CONFIG"

PIDS=()
NAMES=()
start() {  # start NAME CMD...: in the background, stdout/stderr to out/demo/logs/NAME.{out,err}
  local name=$1; shift
  "$@" >"$OUT/logs/$name.out" 2>"$OUT/logs/$name.err" &
  PIDS+=("$!")
  NAMES+=("$name")
}
wait_line() {  # wait_line FILE REGEX TIMEOUT_S: prints the first matching line
  local end=$((SECONDS + $3))
  until grep -Eq -- "$2" "$1" 2>/dev/null; do
    ((SECONDS < end)) || { echo "demo: no '$2' in $1 within $3 s" >&2; tail -n 5 "$1" "${1%.*}.err" >&2; exit 1; }
    sleep 0.05
  done
  grep -E -m1 -- "$2" "$1"
}
stop_all() {  # every process we started, newest first: SIGTERM, then wait (SIGKILL after 10 s)
  local i pid end
  for ((i = ${#PIDS[@]} - 1; i >= 0; --i)); do kill -TERM "${PIDS[$i]}" 2>/dev/null || true; done
  end=$((SECONDS + 10))
  for pid in "${PIDS[@]}"; do
    while kill -0 "$pid" 2>/dev/null && ((SECONDS < end)); do sleep 0.05; done
    kill -KILL "$pid" 2>/dev/null || true
    wait "$pid" 2>/dev/null || true
  done
  # A process that had to be killed leaves its data-sharing segments (GUID bytes 4-5 = its pid, little endian).
  for pid in "${PIDS[@]}"; do
    rm -f /dev/shm/fast_datasharing_01.0f.??.??."$(printf '%02x' $((pid & 0xff)))"."$(printf '%02x' $(((pid >> 8) & 0xff)))".*
  done
  PIDS=()
}
trap stop_all EXIT
trap 'echo "demo: interrupted" >&2; exit 130' INT TERM

start lens_emulator "$BUILD/tools/lens_emulator/lens_emulator"
pty=$(wait_line "$OUT/logs/lens_emulator.out" '^/dev/' 10)
start lens_control "$BUILD/services/lens_control/lens_control" --config "$CONFIG" --device "$pty"
wait_line "$OUT/logs/lens_control.err" 'lens_control: lens ' 15 >/dev/null
start fake_camera "$BUILD/tools/fake_camera/fake_camera" --config "$CONFIG"
wait_line "$OUT/logs/fake_camera.out" '^ready ' 30 >/dev/null
start focus_measure_0 "$BUILD/services/focus_measure/focus_measure" --config "$CONFIG" --worker-id 0
start focus_measure_1 "$BUILD/services/focus_measure/focus_measure" --config "$CONFIG" --worker-id 1
start depth_fit "$BUILD/services/depth_fit/depth_fit" --config "$CONFIG" --png-dir "$OUT/depth"
start brake_monitor "$BUILD/services/brake_monitor/brake_monitor" --config "$CONFIG"
for name in focus_measure_0 focus_measure_1 depth_fit brake_monitor; do
  wait_line "$OUT/logs/$name.err" 'ready' 20 >/dev/null
done
echo "demo: $SWEEPS sweeps of approaching_obstacle.yaml (DDS domain $FOCUSDEPTH_DDS_DOMAIN); logs in $OUT/logs"
tail -n +1 -f "$OUT/logs/brake_monitor.out" &
TAIL=$!
status=0
"$BUILD/services/acquisition/acquisition" --config "$CONFIG" --sweeps "$SWEEPS" \
  >"$OUT/logs/acquisition.out" 2>"$OUT/logs/acquisition.err" || status=$?
# The last sweep's map and decision follow its last frame by a few tens of milliseconds.
end=$((SECONDS + 5))
until grep -Eq "^sweep [0-9]+ .*frames" "$OUT/logs/brake_monitor.out" &&
      [[ $(grep -Ec '^sweep [0-9]+ ' "$OUT/logs/brake_monitor.out") -ge $SWEEPS ]] || ((SECONDS >= end)); do
  sleep 0.1
done
sleep 0.3
kill "$TAIL" 2>/dev/null || true
wait "$TAIL" 2>/dev/null || true
stop_all
echo "demo: acquisition exited $status: $(tail -n 1 "$OUT/logs/acquisition.err")"
echo "demo: colour depth maps: $(ls "$OUT/depth" | wc -l) in $OUT/depth"
last=$(grep -E '^sweep [0-9]+ ' "$OUT/logs/brake_monitor.out" | tail -n 1 || true)
if [[ $last != *"  BRAKE  "* ]]; then
  echo "demo: FAILED: the last decision is not BRAKE: ${last:-none}" >&2
  exit 1
fi
echo "demo: ends with BRAKE, as it must: the obstacle is inside the stopping distance"
