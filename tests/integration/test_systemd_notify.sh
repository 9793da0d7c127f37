#!/usr/bin/env bash
# The services speak systemd's notify protocol to a $NOTIFY_SOCKET this test listens on (notify_listener.py: a real
# AF_UNIX datagram socket, as systemd's; one a path, one in the abstract namespace): READY=1 only once each has
# printed its ready line (brake_monitor, depth_fit, focus_measure, lens_control on the lens emulator with the lens
# open, acquisition with fake_camera's camera open); brake_monitor and depth_fit, given WATCHDOG_USEC, kick
# WATCHDOG=1 from their work loops at half the interval — steadily, never more often, none while SIGSTOPped, again
# after SIGCONT —, and one with a 0.9 s loop kicks no more often than the loop passes (the kick is the loop's); the
# others, without it, never kick; SIGTERM: STOPPING=1 last, then a clean exit. Without
# NOTIFY_SOCKET nothing is sent (every other test runs so).
source "$(dirname "$0")/lib.sh"
fd_init "$@"

CONFIG=$FD_TMP/deploy.yaml
fd_local_deployment "$CONFIG" -e "s|^(  file:) \.\./scenes/|\1 $FD_SOURCE/deploy/scenes/|"
# A brake_monitor whose deadline-check loop passes every 0.9 s: its kicks follow that loop, not a timer of their own.
SLOW=$FD_TMP/slow.yaml
fd_local_deployment "$SLOW" -e "s|^(  file:) \.\./scenes/|\1 $FD_SOURCE/deploy/scenes/|" -e 's/^(  check_period_s:) .*/\1 0.9/'
grep -q '^  check_period_s: 0.9$' "$SLOW" || fd_fail "no check_period_s in local.yaml"
WATCHDOG_S=1  # WATCHDOG_USEC=1000000: kicks every 0.5 s
for b in services/brake_monitor/brake_monitor services/depth_fit/depth_fit services/focus_measure/focus_measure \
         services/lens_control/lens_control tools/lens_emulator/lens_emulator \
         services/acquisition/acquisition tools/fake_camera/fake_camera; do
  [[ -x $FD_BUILD/$b ]] || fd_fail "missing $FD_BUILD/$b (build it first)"
done

# notify_start NAME SOCKET READY_REGEX WATCHDOG_USEC|- CMD…: a listener on SOCKET, then CMD with NOTIFY_SOCKET (and
# WATCHDOG_USEC unless -) in its environment; its datagrams are logged to $FD_TMP/NAME.notify. START_S[NAME]: when.
declare -A START_S
notify_start() {
  local name=$1 socket=$2 ready=$3 usec=$4
  shift 4
  fd_start "${name}_listener" python3 "$FD_LIB_DIR/notify_listener.py" "$socket" "$FD_TMP/$name.notify" \
    "$FD_TMP/$name.err" "$ready"
  fd_wait_line "$FD_TMP/${name}_listener.out" '^listening$' 10 >/dev/null || fd_fail "$name's listener did not start"
  START_S[$name]=$(date +%s.%N)
  if [[ $usec == - ]]; then
    fd_start "$name" env -u WATCHDOG_USEC NOTIFY_SOCKET="$socket" "$@"
  else
    fd_start "$name" env NOTIFY_SOCKET="$socket" WATCHDOG_USEC="$usec" "$@"
  fi
}

# kicks NAME [FROM_S]: the WATCHDOG=1 datagrams NAME sent (from FROM_S on, listener seconds), one time a line.
kicks() { awk -v from="${2:-0}" '$2 == "WATCHDOG=1" && $1 >= from { print $1 }' "$FD_TMP/$1.notify"; }
# last_stamp NAME: the time of the last datagram NAME sent (listener seconds), 0 before any.
last_stamp() { awk '$1 ~ /^[0-9.]+$/ { t = $1 } END { print t + 0 }' "$FD_TMP/$1.notify"; }

notify_start brake "$FD_TMP/brake.sock" 'brake_monitor: ready' 1000000 \
  "$FD_BUILD/services/brake_monitor/brake_monitor" --config "$CONFIG"
notify_start brake_slow "$FD_TMP/brake_slow.sock" 'brake_monitor: ready' 1000000 \
  "$FD_BUILD/services/brake_monitor/brake_monitor" --config "$SLOW"
notify_start depth_fit "@fd-notify-$$-depth_fit" 'depth_fit: ready' 1000000 \
  "$FD_BUILD/services/depth_fit/depth_fit" --config "$CONFIG"
notify_start fm0 "$FD_TMP/fm0.sock" 'focus_measure 0: ready' - \
  "$FD_BUILD/services/focus_measure/focus_measure" --config "$CONFIG" --worker-id 0
fd_start lens_emulator "$FD_BUILD/tools/lens_emulator/lens_emulator" --settle-ms 1
pty=$(fd_wait_line "$FD_TMP/lens_emulator.out" '^/dev/' 10) || fd_fail "lens_emulator gave no device"
# The lens opened (its firmware line) before READY=1: the ready regex is that line, printed before "running".
notify_start lens_control "$FD_TMP/lens_control.sock" "lens_control: lens $pty firmware" - \
  "$FD_BUILD/services/lens_control/lens_control" --config "$CONFIG" --device "$pty"
# acquisition (its own main, not run_service's): ready once the camera is open; no focus worker needed for that.
fd_start fake_camera "$FD_BUILD/tools/fake_camera/fake_camera" --config "$CONFIG"
fd_wait_line "$FD_TMP/fake_camera.out" '^ready 127\.0\.0\.1 ' 30 >/dev/null || fd_fail "fake_camera not ready"
notify_start acquisition "$FD_TMP/acquisition.sock" 'acquisition: running' - \
  "$FD_BUILD/services/acquisition/acquisition" --config "$CONFIG"

for name in brake brake_slow depth_fit fm0 lens_control acquisition; do
  fd_wait_line "$FD_TMP/$name.notify" 'READY=1' 60 >/dev/null || fd_fail "$name sent no READY=1"
  grep -qx 'ready-line-before-READY yes' "$FD_TMP/$name.notify" ||
    fd_fail "$name: READY=1 came before its ready line: $(cat "$FD_TMP/$name.notify")"
  [[ $(grep -c 'READY=1' "$FD_TMP/$name.notify") -eq 1 ]] || fd_fail "$name: READY=1 more than once"
  fd_log "$name: READY=1 after its ready line: $(grep -m1 'READY=1' "$FD_TMP/$name.notify")"
done

# Kicks while running: in the 4 s after every service is ready at least 3 (8 due: load may delay kicks, never add
# them), and since the start no more than one per half interval (+1, the first): the loops pass every 10-20 ms, so
# unpaced kicks would be ~200 in 4 s. (Counted, not spaced: under load the listener may receive two at once.)
sleep 4
for name in brake depth_fit; do
  count=$(kicks "$name" | wc -l)
  most=$(awk -v t0="${START_S[$name]}" -v t1="$(date +%s.%N)" -v w="$WATCHDOG_S" 'BEGIN { printf "%d", (t1 - t0) / (w / 2) + 1 }')
  ((count >= 3)) || fd_fail "$name: $count WATCHDOG=1 in 4 s after it was ready: $(cat "$FD_TMP/$name.notify")"
  ((count <= most)) || fd_fail "$name: $count WATCHDOG=1 since its start, more than one a half interval ($most)"
  fd_log "$name: $count WATCHDOG=1 so far (at most $most at one a half interval of ${WATCHDOG_S} s)"
done

# The kick comes from the work loop: brake_slow's loop passes every 0.9 s, so its kicks (due every 0.5 s) come at
# most one a pass — a kicking timer of its own would send one every 0.5 s. Counted from READY=1 to the last kick in
# listener time: pass k never comes before k × 0.9 s after the first (sleep_until a fixed schedule), so at most
# span / 0.9 + 1 kicks, +3 for a READY=1 the listener received late (up to 2.7 s) — load only delays passes.
ready_at=$(awk '$2 ~ /^READY=1/ { print $1; exit }' "$FD_TMP/brake_slow.notify")
mapfile -t slow < <(kicks brake_slow "$ready_at")
((${#slow[@]} >= 2)) || fd_fail "brake_slow: ${#slow[@]} WATCHDOG=1: $(cat "$FD_TMP/brake_slow.notify")"
span=$(awk -v a="$ready_at" -v b="${slow[-1]}" 'BEGIN { printf "%.2f", b - a }')
awk -v n="${#slow[@]}" -v s="$span" 'BEGIN { exit !(n <= s / 0.9 + 4) }' ||
  fd_fail "brake_slow: ${#slow[@]} kicks in $span s, more than its 0.9 s loop passes: not from the loop"
grep -q 'warning: check_period_s 0.9 s exceeds half of WatchdogSec' "$FD_TMP/brake_slow.err" ||
  fd_fail "brake_slow did not warn of its slow loop: $(cat "$FD_TMP/brake_slow.err")"
! grep -q 'exceeds half of WatchdogSec' "$FD_TMP/brake.err" || fd_fail "brake_monitor warned at check_period_s 0.02"
fd_log "brake_slow (loop every 0.9 s): ${#slow[@]} kicks in $span s (a 0.5 s timer: $(awk -v s="$span" 'BEGIN { printf "%d", s / 0.5 + 1 }'))"

# A stopped process kicks no more; resumed, it kicks again (systemd would have restarted it after the interval).
kill -STOP "$(fd_pid brake)"
sleep 0.5  # a datagram sent just before the stop is received by now
from=$(awk -v t="$(last_stamp brake)" 'BEGIN { print t + 0.001 }')
sleep 2
stopped_kicks=$(kicks brake "$from" | wc -l)
kill -CONT "$(fd_pid brake)"
((stopped_kicks == 0)) || fd_fail "brake_monitor kicked $stopped_kicks times while SIGSTOPped"
before=$(kicks brake | wc -l)
end=$((SECONDS + 10))
while (($(kicks brake | wc -l) == before)) && ((SECONDS < end)); do sleep 0.1; done
(($(kicks brake | wc -l) > before)) || fd_fail "brake_monitor did not kick again after SIGCONT"
fd_log "brake_monitor: no kick in 2 s SIGSTOPped, kicking again after SIGCONT"

for name in fm0 lens_control acquisition; do
  ! grep -q 'WATCHDOG=1' "$FD_TMP/$name.notify" || fd_fail "$name kicked a watchdog it was not given"
done

for name in acquisition brake brake_slow depth_fit fm0 lens_control; do
  fd_stop "$name" 15 || fd_fail "$name did not exit 0 on SIGTERM"
  sleep 0.2  # the listener has logged the last datagram
  last=$(awk '$2 != "" && $1 ~ /^[0-9.]+$/ { m = $2 } END { print m }' "$FD_TMP/$name.notify")
  [[ $last == STOPPING=1 ]] || fd_fail "$name: last message '$last', not STOPPING=1: $(tail -n 3 "$FD_TMP/$name.notify")"
done
fd_log "every service: STOPPING=1 last, exit 0"
fd_stop fake_camera 5 || true
fd_stop lens_emulator 5 || true
fd_log "PASS"
