#!/usr/bin/env bash
# lens_control against a misbehaving lens: corrupt replies now and then (retried, all fine), always (a clear
# LENS_BAD_REPLY), a lens that goes silent (LENS_TIMEOUT, FAILED health, reconnect once it answers again), a
# missing device and a bad config. lens_control never crashes and never reports a failure as success.
source "$(dirname "$0")/lib.sh"
fd_init "$@"

EMULATOR=$FD_BUILD/tools/lens_emulator/lens_emulator
CONTROL=$FD_BUILD/services/lens_control/lens_control
COMMAND=$FD_BUILD/tools/lens_command/lens_command
CONFIG=$FD_SOURCE/deploy/config/local.yaml
for b in "$EMULATOR" "$CONTROL" "$COMMAND"; do [[ -x $b ]] || fd_fail "missing $b (build it first)"; done

# command POWER PLANE: runs lens_command, sets $out and $rc.
command() {
  set +e
  out=$("$COMMAND" --config "$CONFIG" --power "$1" --sweep 1 --plane "$2" --timeout 10)
  rc=$?
  set -e
}
health() { "$COMMAND" --config "$CONFIG" --health --timeout 10; }

start_pair() {  # NAME EMULATOR-ARGS...
  local name=$1; shift
  fd_start "emu_$name" "$EMULATOR" "$@"
  device=$(fd_wait_line "$FD_TMP/emu_$name.out" '^/dev/' 5) || fd_fail "$name: emulator printed no device"
  fd_start "lc_$name" "$CONTROL" --config "$CONFIG" --device "$device"
  fd_wait_line "$FD_TMP/lc_$name.err" "lens_control: running" 10 >/dev/null || fd_fail "$name: lens_control not running"
}
stop_pair() {
  fd_stop "lc_$1" 10 || fd_fail "$1: lens_control exit status $? on SIGTERM"
  fd_stop "emu_$1" 5 || true
}

fd_log "every third reply corrupt: retries hide it"
start_pair flaky --bad-crc-every 3
for plane in 1 2 3 4; do
  command 15 "$plane"
  [[ $rc -eq 0 && $out == *"status=LENS_OK"* ]] || fd_fail "flaky lens, plane $plane: rc=$rc $out"
done
stop_pair flaky

fd_log "every reply corrupt: a clear bad-reply error"
start_pair corrupt --bad-crc-every 1
command 15 1
[[ $rc -eq 1 && $out == *"status=LENS_BAD_REPLY"* && $out == *"CRC mismatch"* ]] || fd_fail "corrupt lens: rc=$rc $out"
h=$(health) || fd_fail "corrupt lens: no health"
[[ $h == *"state=FAILED"* && $h == *"CRC mismatch"* ]] || fd_fail "corrupt lens health: $h"
fd_alive lc_corrupt || fd_fail "lens_control died on a corrupt lens"
stop_pair corrupt

fd_log "lens goes silent, then comes back"
start_pair silent
command 12 1
[[ $rc -eq 0 ]] || fd_fail "silent lens, before: rc=$rc $out"
kill -USR1 "$(fd_pid emu_silent)"
fd_wait_line "$FD_TMP/emu_silent.err" "lens_emulator: silent" 5 >/dev/null || fd_fail "emulator did not go silent"
command 13 2
# LENS_TIMEOUT if the command met the silence first; LENS_NOT_CONNECTED if the temperature poll did and dropped the
# session, so the command's reconnect found no handshake. Both say "no reply".
[[ $rc -eq 1 && ($out == *"status=LENS_TIMEOUT"* || $out == *"status=LENS_NOT_CONNECTED"*) && $out == *"no reply"* ]] ||
  fd_fail "silent lens: rc=$rc $out"
h=$(health) || fd_fail "silent lens: no health"
[[ $h == *"state=FAILED"* ]] || fd_fail "silent lens health: $h"
kill -USR1 "$(fd_pid emu_silent)"
fd_wait_line "$FD_TMP/lc_silent.err" "reconnected" 15 >/dev/null || fd_fail "lens_control did not reconnect"
command 14 3
[[ $rc -eq 0 && $out == *"applied_dpt=14 "* ]] || fd_fail "after reconnect: rc=$rc $out"
stop_pair silent

fd_log "device missing"
fd_start lc_missing "$CONTROL" --config "$CONFIG" --device /dev/focusdepth-no-such-lens
fd_wait_line "$FD_TMP/lc_missing.err" "lens_control: running" 10 >/dev/null || fd_fail "missing device: not running"
command 12 1
[[ $rc -eq 1 && $out == *"status=LENS_NOT_CONNECTED"* && $out == *"no-such-lens: cannot open"* ]] ||
  fd_fail "missing device: rc=$rc $out"
fd_stop lc_missing 10 || fd_fail "missing device: lens_control exit status $?"

fd_log "bad configuration"
bad=$FD_TMP/bad.yaml
sed 's/^  settle_time_s:.*/  settle_time_s: fast/' "$CONFIG" >"$bad"
sed -i "s|profile_file: ../dds/local.xml|profile_file: $FD_SOURCE/deploy/dds/local.xml|" "$bad"
set +e
"$CONTROL" --config "$bad" --device /dev/null 2>"$FD_TMP/bad.err"
rc=$?
set -e
[[ $rc -eq 2 ]] && grep -q "bad.yaml:[0-9]*: lens_control.settle_time_s" "$FD_TMP/bad.err" ||
  fd_fail "bad config: rc=$rc $(cat "$FD_TMP/bad.err")"

echo "test_lens_faults: 1 passed, 0 failed"
