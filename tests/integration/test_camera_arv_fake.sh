#!/usr/bin/env bash
# Aravis' own GigE Vision fake camera (arv-fake-gv-camera-0.8 -i 127.0.0.1) streams free-running through
# AravisCamera with the stream counters read back: first clean (every frame whole, nothing counted as lost), then
# losing 1 in 1000 packets (~17% of 190-packet frames) (the broken frames are counted as failures, skipped, and show up as frame-id gaps in
# dropped_before; only whole frames are returned).
source "$(dirname "$0")/lib.sh"
fd_init "$@"
probe=$FD_BUILD/tools/fake_camera/camera_probe
[[ -x $probe ]] || fd_fail "camera_probe not built in $FD_BUILD"
command -v arv-fake-gv-camera-0.8 >/dev/null || fd_fail "arv-fake-gv-camera-0.8 (aravis-tools) missing"

# run_probe NAME LOST_PER_1000: serves Aravis' fake, grabs 20 frames of 512x512 into $FD_TMP/NAME.out.
run_probe() {
  local name=$1 lost=$2
  fd_start "arv_$name" arv-fake-gv-camera-0.8 -i 127.0.0.1 -s ARV01 -r "$lost"
  local ok=
  for _ in $(seq 50); do  # it prints nothing when ready: probe until it answers
    if "$probe" --device 127.0.0.1 --trigger free_run --frame-rate 25 --frames 1 --exposure-us 20000 \
        >"$FD_TMP/$name.first" 2>&1 && grep -q 'serial=ARV01' "$FD_TMP/$name.first"; then ok=1; break; fi
    sleep 0.2
  done
  [[ -n $ok ]] || fd_fail "Aravis' fake camera did not answer: $(cat "$FD_TMP/$name.first")"
  "$probe" --device 127.0.0.1 --trigger free_run --frame-rate 50 --frames 20 --width 512 --height 512 \
    --exposure-us 20000 --timeout-ms 3000 >"$FD_TMP/$name.out" 2>&1 || fd_fail "probe failed: $(cat "$FD_TMP/$name.out")"
  fd_stop "arv_$name" || true  # Aravis' tool has no SIGTERM handler: 143 is its normal end
  grep -E '^(counters|stream_info)' "$FD_TMP/$name.out" >&2
  [[ $(grep -c '^frame [0-9]* id=.* size=512x512 bytes=262144 ' "$FD_TMP/$name.out") -eq 20 ]] ||
    fd_fail "$name: not 20 whole frames"
}

# counter NAME KEY: a value of the counters line.
counter() { grep '^counters ' "$FD_TMP/$1.out" | sed -E "s/.* $2=([0-9]+).*/\1/"; }

# check_gaps NAME: the frame-id gaps between returned frames equal the dropped_before they report, and their sum
# the dropped counter.
check_gaps() {
  /usr/bin/python3 - "$FD_TMP/$1.out" <<'PY' || fd_fail "$1: frame-id gaps disagree with dropped_before"
import re, sys
ids, drops, total = [], [], None
for line in open(sys.argv[1]):
    m = re.match(r"frame \d+ id=(\d+) .* dropped_before=(\d+)", line)
    if m:
        ids.append(int(m.group(1))); drops.append(int(m.group(2)))
    m = re.match(r"counters .* dropped=(\d+)", line)
    if m:
        total = int(m.group(1))
gaps = [(b - a) % 65535 - 1 for a, b in zip(ids, ids[1:])]  # GigE Vision 1.x ids wrap 65535 -> 1
assert gaps == drops[1:], (gaps, drops)
assert total == sum(drops), (total, drops)
PY
}

run_probe clean 0
check_gaps clean
(($(counter clean completed) >= 20)) || fd_fail "clean: stream completed $(counter clean completed) < 20"
[[ $(counter clean grabbed) -eq 20 && $(counter clean failures) -eq 0 && $(counter clean incomplete) -eq 0 &&
   $(counter clean timeouts) -eq 0 ]] || fd_fail "clean: counters wrong"

# Loss is random: a broken frame before the first whole one leaves no gap to see, and a run may lose nothing. What
# must hold in every run is checked in every run; a run that shows the skipped frames as gaps is required within
# five (the chance of none is below 1e-4).
seen_gap=
for attempt in 1 2 3 4 5; do
  run_probe lossy 1
  check_gaps lossy
  [[ $(counter lossy incomplete) -eq $(counter lossy failures) ]] || fd_fail "lossy: skipped buffers != stream failures"
  if (($(counter lossy failures) > 0 && $(counter lossy missing_packets) > 0 && $(counter lossy dropped) >= 1)); then
    seen_gap=1
    break
  fi
  fd_log "lossy run $attempt: no skipped frame between whole ones, again"
done
[[ -n $seen_gap ]] || fd_fail "lossy: in 5 runs with 0.1% of packets lost, no failed frame was counted as a frame-id gap"
fd_log "PASS"
