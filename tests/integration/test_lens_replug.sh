#!/usr/bin/env bash
# Unplug and replug under lens_control: lens_emulator --link keeps a stable device name (like /dev/serial/by-id);
# SIGUSR2 pulls the cable (the pty hangs up and vanishes) and puts it back (a new pty behind the same name).
# lens_control must report the loss in ServiceHealth (FAILED, published at once) within 100 ms while idle, answer
# commands with LENS_NOT_CONNECTED while the lens is away, and reconnect by itself when it returns.
source "$(dirname "$0")/lib.sh"
fd_init "$@"

EMULATOR=$FD_BUILD/tools/lens_emulator/lens_emulator
CONTROL=$FD_BUILD/services/lens_control/lens_control
COMMAND=$FD_BUILD/tools/lens_command/lens_command
SINK=$FD_BUILD/tools/fake_camera/frame_sink
for b in "$EMULATOR" "$CONTROL" "$COMMAND" "$SINK"; do [[ -x $b ]] || fd_fail "missing $b (build it first)"; done
CONFIG=$FD_TMP/deploy.yaml
fd_local_deployment "$CONFIG" -e 's/^(  reconnect_period_s:) [0-9.]+/\1 0.2/'
grep -q 'reconnect_period_s: 0.2' "$CONFIG" || fd_fail "could not set reconnect_period_s"

LINK=$FD_TMP/ttyLens
fd_start emulator "$EMULATOR" --firmware A --min-dpt 8.3 --max-dpt 20 --link "$LINK"
fd_wait_line "$FD_TMP/emulator.out" "^$LINK\$" 5 >/dev/null || fd_fail "emulator did not make $LINK"
fd_start control "$CONTROL" --config "$CONFIG" --device "$LINK"
fd_wait_line "$FD_TMP/control.err" "firmware A .* focal power 8.3..20 dpt" 10 >/dev/null || fd_fail "lens_control did not open"
fd_start sink "$SINK" --config "$CONFIG" --worker-id 9 --health lens_control
fd_wait_line "$FD_TMP/sink.out" "^health service=lens_control state=1 " 15 >/dev/null || fd_fail "no OK heartbeat"
out=$("$COMMAND" --config "$CONFIG" --power 12 --sweep 1 --plane 1 --timeout 10) || fd_fail "before: $out"

# replug_round ROUND: one unplug/replug, timed by a watcher that sends the signal itself and polls the logs every
# millisecond (bash's own polling costs more than the latency it would measure).
replug_round() {
  /usr/bin/python3 - "$(fd_pid emulator)" "$FD_TMP/control.err" "$FD_TMP/sink.out" "$1" <<'PY'
import os, signal, sys, time
pid, control, sink, phase = int(sys.argv[1]), sys.argv[2], sys.argv[3], sys.argv[4]
def count(path, text):
    with open(path) as f:
        return sum(text in line for line in f)
def wait(path, text, before, limit_s):
    t0 = time.monotonic()
    while count(path, text) <= before:
        if time.monotonic() - t0 > limit_s:
            sys.exit(f"no '{text}' in {path} within {limit_s} s")
        time.sleep(0.001)
    return time.monotonic()
if phase == "unplug":
    lost, failed = count(control, "link lost"), count(sink, "state=3 ")
    t0 = time.monotonic(); os.kill(pid, signal.SIGUSR2)
    t_log = wait(control, "link lost", lost, 5); t_health = wait(sink, "state=3 ", failed, 5)
    print(f"{(t_log - t0) * 1e3:.0f} {(t_health - t0) * 1e3:.0f}")
else:
    back = count(control, "reconnected to")
    t0 = time.monotonic(); os.kill(pid, signal.SIGUSR2)
    print(f"{(wait(control, 'reconnected to', back, 10) - t0) * 1e3:.0f}")
PY
}

for round in 1 2 3; do
  read -r detect_ms health_ms < <(replug_round unplug) || fd_fail "round $round: the loss was not reported"
  [[ -n ${health_ms:-} ]] || fd_fail "round $round: the loss was not reported"
  fd_log "round $round: unplug seen by lens_control after ${detect_ms} ms, FAILED ServiceHealth received after ${health_ms} ms"
  ((health_ms <= 100)) || fd_fail "round $round: loss reported after ${health_ms} ms (> 100 ms)"

  set +e
  out=$("$COMMAND" --config "$CONFIG" --power 13 --sweep 2 --plane "$round" --timeout 10)
  rc=$?
  set -e
  [[ $rc -eq 1 && $out == *"status=LENS_NOT_CONNECTED"* ]] || fd_fail "round $round: while unplugged: rc=$rc $out"

  back_ms=$(replug_round replug) || fd_fail "round $round: lens_control did not reconnect"
  fd_log "round $round: re-plug → lens_control reconnected after ${back_ms} ms (reconnect_period_s 0.2)"
  out=$("$COMMAND" --config "$CONFIG" --power 14 --sweep 3 --plane "$round" --timeout 10) ||
    fd_fail "round $round: after replug: $out"
  [[ $out == *"status=LENS_OK"* && $out == *"applied_dpt=14 "* ]] || fd_fail "round $round: after replug: $out"
done
fd_stop control 10 || fd_fail "lens_control did not exit 0 on SIGTERM"
fd_log "PASS"
