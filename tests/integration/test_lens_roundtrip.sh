#!/usr/bin/env bash
# lens_emulator + lens_control + lens_command in a loopback-only namespace: a LensCommand is applied and answered
# with the applied focal power, an out-of-range one with an error (counted in ServiceHealth), for firmware A and B;
# SIGTERM stops lens_control cleanly.
source "$(dirname "$0")/lib.sh"
fd_init "$@"

EMULATOR=$FD_BUILD/tools/lens_emulator/lens_emulator
CONTROL=$FD_BUILD/services/lens_control/lens_control
COMMAND=$FD_BUILD/tools/lens_command/lens_command
CONFIG=$FD_SOURCE/deploy/config/local.yaml
for b in "$EMULATOR" "$CONTROL" "$COMMAND"; do [[ -x $b ]] || fd_fail "missing $b (build it first)"; done

for firmware in A B; do
  fd_log "firmware $firmware"
  fd_start "emulator_$firmware" "$EMULATOR" --firmware "$firmware" --min-dpt 8.3 --max-dpt 20
  device=$(fd_wait_line "$FD_TMP/emulator_$firmware.out" '^/dev/' 5) || fd_fail "emulator printed no device"
  fd_start "control_$firmware" "$CONTROL" --config "$CONFIG" --device "$device"
  fd_wait_line "$FD_TMP/control_$firmware.err" "firmware $firmware .* focal power 8.3..20 dpt" 10 >/dev/null ||
    fd_fail "lens_control did not open the lens"

  out=$("$COMMAND" --config "$CONFIG" --power 18.5 --sweep 7 --plane 3 --timeout 10) ||
    fd_fail "in-range command not answered LENS_OK: $out"
  [[ $out == *"status=LENS_OK"* && $out == *"applied_dpt=18.5 "* && $out == *"settled=1"* ]] ||
    fd_fail "unexpected answer: $out"

  set +e
  out=$("$COMMAND" --config "$CONFIG" --power 25 --sweep 7 --plane 4 --timeout 10)
  rc=$?
  set -e
  [[ $rc -eq 1 && $out == *"status=LENS_OUT_OF_RANGE"* && $out == *"outside the lens's range"* ]] ||
    fd_fail "out-of-range command: rc=$rc $out"

  health=$("$COMMAND" --config "$CONFIG" --health --timeout 10) || fd_fail "no ServiceHealth"
  [[ $health == *"received=2"* && $health == *"errors=1"* && $health == *"plane 4"* ]] ||
    fd_fail "ServiceHealth does not count the error: $health"

  fd_stop "control_$firmware" 10 || fd_fail "lens_control did not exit 0 on SIGTERM (status $?)"
  grep -q "lens_control: stopped" "$FD_TMP/control_$firmware.err" || fd_fail "lens_control did not stop cleanly"
  fd_stop "emulator_$firmware" 5 || fd_fail "lens_emulator did not exit 0"
done
echo "test_lens_roundtrip: 1 passed, 0 failed"
