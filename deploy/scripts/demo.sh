#!/usr/bin/env bash
# The DDS demo (`make demo`): the whole single-host deployment as separate processes — lens_emulator, lens_control,
# fake_camera (deploy/scenes/approaching_obstacle.yaml), acquisition, 2× focus_measure, depth_fit, brake_monitor —
# inside a loopback-only network namespace. Prints one line per sweep (sweep id, frames, latency, coverage, nearest
# obstacle, brake state), writes colour depth maps to out/demo/, stops every process after DEMO_SWEEPS sweeps (or on
# Ctrl-C) and fails unless the last decision is BRAKE: the obstacle ends inside the stopping distance.
# Secured (DDS Security, local.yaml's dds.security): the identities are made into out/security on first use
# (deploy/security/focusdepth-pki init + services) and reused after; FOCUSDEPTH_DDS_SECURITY=off runs unsecured.
#   deploy/scripts/demo.sh BUILD_DIR        (DEMO_SWEEPS=N to change the number of sweeps, default 10)
#   deploy/scripts/demo.sh BIN_DIR          the installed binaries (/usr/bin): data from BIN_DIR/../share/focusdepth
#   focusdepth-demo [BIN_DIR]               this script, installed: its own folder's binaries; maps to ./focusdepth-demo
# DEMO_OUT=DIR writes the logs and maps there instead.
set -euo pipefail
SELF=$(cd "$(dirname "$0")" && pwd)/$(basename "$0")
if [[ $# -eq 0 && -x $(dirname "$SELF")/lens_control ]]; then
  set -- "$(dirname "$SELF")"
fi
[[ $# -ge 1 ]] || { echo "usage: $0 BUILD_DIR|BIN_DIR" >&2; exit 2; }
case $1 in
  --help | -h) echo "usage: $(basename "$0") [BUILD_DIR|BIN_DIR]   (DEMO_SWEEPS=N, DEMO_OUT=DIR)"; exit 0 ;;
  --version)  # the version of the focusdepth beside it (installed) or of the checkout's build tree
    for cli in "$(dirname "$SELF")/focusdepth" "$(dirname "$SELF")/../../build/release/tools/focusdepth/focusdepth"; do
      [[ -x $cli ]] && { echo "$(basename "$0") $("$cli" --version | cut -d' ' -f2)"; exit 0; }
    done
    echo "$0: no focusdepth beside it to take the version from" >&2; exit 1 ;;
esac
if [[ "${FOCUSDEPTH_IN_NETNS:-}" != 1 ]]; then
  flags=(-n)
  [[ $(id -u) -eq 0 ]] || flags=(-rn)
  exec unshare "${flags[@]}" -- env FOCUSDEPTH_IN_NETNS=1 bash -c 'ip link set lo up && exec "$@"' bash "$SELF" "$@"
fi
BUILD=$(cd "$1" && pwd)
SWEEPS=${DEMO_SWEEPS:-10}
declare -A EXE
if [[ -x $BUILD/lens_control ]]; then  # installed binaries, data beside them in share/focusdepth
  DATA=$(cd "$BUILD/../share/focusdepth" && pwd)
  OUT=${DEMO_OUT:-$PWD/focusdepth-demo}
  for name in lens_emulator lens_control fake_camera acquisition focus_measure depth_fit brake_monitor; do
    EXE[$name]=$BUILD/$name
  done
else  # a build tree of this checkout
  ROOT=$(cd "$(dirname "$SELF")/../.." && pwd)
  DATA=$ROOT/deploy
  OUT=${DEMO_OUT:-$ROOT/out/demo}
  for exe in tools/lens_emulator/lens_emulator services/lens_control/lens_control tools/fake_camera/fake_camera \
             services/acquisition/acquisition services/focus_measure/focus_measure services/depth_fit/depth_fit \
             services/brake_monitor/brake_monitor; do
    EXE[$(basename "$exe")]=$BUILD/$exe
  done
fi
for name in "${!EXE[@]}"; do
  [[ -x ${EXE[$name]} ]] || { echo "$0: ${EXE[$name]} is not built" >&2; exit 1; }
done
# Shared memory crosses network namespaces: a domain of our own keeps other runs on this machine apart.
export FOCUSDEPTH_DDS_DOMAIN=${FOCUSDEPTH_DDS_DOMAIN:-$((100 + RANDOM % 120))}

# The deployment is config/local.yaml of DATA (its relative paths resolve through the links), plus a 30-plane
# depth-of-field sweep when it names no sweep plan, so that a sweep takes about a second on an idle machine.
rm -rf "$OUT"
mkdir -p "$OUT/config" "$OUT/logs" "$OUT/depth"
# The simulated camera sees the emulated lens itself (common/lens/emulated_lens_optics.hpp).
export FOCUSDEPTH_SIM_LENS_STATE=$OUT/emulated_lens_optics
ln -s "$DATA/dds" "$OUT/dds"
# The scene, slowed down: at 10 m/s its obstacle goes from 12 m to 0.5 m in 1.15 s, within the first sweep of a
# shared 2-core machine (~1 s a sweep). At 2 m/s, stopping at 1.5 m, the demo shows it come into range (CLEAR),
# inside the warning distance (WARN) and inside the stopping distance (BRAKE, held while it stays there).
mkdir -p "$OUT/scenes"
sed -E 's/^(    approach_speed_mps:) [0-9.]+/\1 2.0/; s/^(    min_distance_m:) [0-9.]+/\1 1.5/' \
  "$DATA/scenes/approaching_obstacle.yaml" >"$OUT/scenes/approaching_obstacle.yaml"
grep -q 'approach_speed_mps: 2.0' "$OUT/scenes/approaching_obstacle.yaml" || { echo "$0: scene not slowed" >&2; exit 1; }
CONFIG=$OUT/config/deploy.yaml
cp "$DATA/config/local.yaml" "$CONFIG"
# local.yaml's security dir is relative to deploy/config/; the demo names its own folder absolutely: out/security of
# the checkout, or ./focusdepth-security beside the installed demo's output (DEMO_SECURITY=DIR for another).
if [[ -n ${ROOT:-} ]]; then
  SECURITY=${DEMO_SECURITY:-$ROOT/out/security}
  PKI=$ROOT/deploy/security/focusdepth-pki
else
  SECURITY=${DEMO_SECURITY:-$PWD/focusdepth-security}
  PKI=$BUILD/focusdepth-pki
fi
sed -i -E "s|^(    dir:) \.\./\.\./out/security |\1 $SECURITY |" "$CONFIG"
grep -q "^    dir: $SECURITY " "$CONFIG" || { echo "$0: no dds.security.dir in local.yaml" >&2; exit 1; }
if [[ ${FOCUSDEPTH_DDS_SECURITY:-on} != off ]]; then
  "$PKI" services "$SECURITY" 2>"$OUT/logs/pki.err" ||
    { echo "$0: focusdepth-pki services $SECURITY failed:" >&2; cat "$OUT/logs/pki.err" >&2; exit 1; }
fi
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

start lens_emulator "${EXE[lens_emulator]}"
pty=$(wait_line "$OUT/logs/lens_emulator.out" '^/dev/' 10)
start lens_control "${EXE[lens_control]}" --config "$CONFIG" --device "$pty"
wait_line "$OUT/logs/lens_control.err" 'lens_control: lens ' 15 >/dev/null
start fake_camera "${EXE[fake_camera]}" --config "$CONFIG"
wait_line "$OUT/logs/fake_camera.out" '^ready ' 30 >/dev/null
start focus_measure_0 "${EXE[focus_measure]}" --config "$CONFIG" --worker-id 0
start focus_measure_1 "${EXE[focus_measure]}" --config "$CONFIG" --worker-id 1
start depth_fit "${EXE[depth_fit]}" --config "$CONFIG" --png-dir "$OUT/depth"
start brake_monitor "${EXE[brake_monitor]}" --config "$CONFIG"
for name in focus_measure_0 focus_measure_1 depth_fit brake_monitor; do
  wait_line "$OUT/logs/$name.err" 'ready' 20 >/dev/null
done
echo "demo: $SWEEPS sweeps of approaching_obstacle.yaml (DDS domain $FOCUSDEPTH_DDS_DOMAIN, security" \
     "${FOCUSDEPTH_DDS_SECURITY:-on}: $SECURITY); logs in $OUT/logs"
tail -n +1 -f "$OUT/logs/brake_monitor.out" &
TAIL=$!
status=0
"${EXE[acquisition]}" --config "$CONFIG" --sweeps "$SWEEPS" \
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
