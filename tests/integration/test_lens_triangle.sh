#!/usr/bin/env bash
# focusdepth lens ... triangle LOW HIGH PERIOD_MS against tools/lens_emulator on a pty, firmware A and B: the
# applied swing and period, the mode confirmed as triangle, read-backs that follow the waveform (within the
# few ms the origin estimate and a read take), a later session back in focal-power mode; a swing outside the lens
# and a bad period exit 2 with one message.
source "$(dirname "$0")/lib.sh"
fd_init "$@"

FD=$FD_BUILD/tools/focusdepth/focusdepth
EMULATOR=$FD_BUILD/tools/lens_emulator/lens_emulator
for b in "$FD" "$EMULATOR"; do [[ -x $b ]] || fd_fail "missing $b (build it first)"; done
"$FD" --help | grep -q '^  lens ' || fd_fail "focusdepth was built without the device tools"

for firmware in A B; do
  fd_start "emu_$firmware" "$EMULATOR" --firmware "$firmware" --min-dpt 8.3 --max-dpt 20
  dev=$(fd_wait_line "$FD_TMP/emu_$firmware.out" '^/dev/' 5) || fd_fail "emulator printed no device"

  "$FD" lens --device "$dev" triangle 10 18 200 --samples 9 >"$FD_TMP/tri_$firmware" || fd_fail "lens triangle failed"
  cat "$FD_TMP/tri_$firmware" >&2
  grep -Eq "^triangle 10\.000\.\.18\.000 dpt, period 200\.000 ms \(5000 mHz\), mode triangle" "$FD_TMP/tri_$firmware" \
    || fd_fail "triangle: applied values or mode"
  /usr/bin/python3 - "$FD_TMP/tri_$firmware" <<'PY' || fd_fail "triangle: read-backs do not follow the waveform"
import re, sys
text = open(sys.argv[1]).read()
rows = [re.match(r"sample (\d+)/9 +t +([\d.]+) ms +read +([\d.]+) dpt +waveform +([\d.]+) dpt +\(read took ([\d.]+) ms\)", l)
        for l in text.splitlines() if l.startswith("sample")]
assert len(rows) == 9 and all(rows), rows
started_ms = float(re.search(r"started in ([\d.]+) ms", text).group(1))
reads = [float(r.group(3)) for r in rows]
assert all(9.995 <= v <= 18.005 for v in reads), reads
# 8 dpt per 100 ms: 0.08 dpt/ms. The lens read its power somewhere within the exchange, and its waveform started
# somewhere within the start's exchange: allow 5 ms plus both (what a loaded host stretches), at that slope.
for r in rows:
    allowed = 0.08 * (5.0 + float(r.group(5)) + started_ms)
    assert abs(float(r.group(3)) - float(r.group(4))) <= allowed, (r.group(0), allowed)
# Up, and down again (the samples' times slip on a loaded host, so the swing is asked of the reads, not exact values).
peak = reads.index(max(reads))
assert 0 < peak < len(reads) - 1 and reads[peak] - reads[0] > 3.0 and reads[peak] - reads[-1] > 3.0, reads
PY
  out=$("$FD" lens --device "$dev" info) || fd_fail "info after triangle failed"
  [[ $out == *"mode          focal power"* ]] || fd_fail "a new session did not bring focal-power mode back: $out"

  fd_expect_fail "tri_range_$firmware" "lens serial $dev: triangle high 25\.0+ dpt outside the lens's range" \
    "$FD" lens --device "$dev" triangle 10 25 100
  fd_stop "emu_$firmware" 5 || fd_fail "lens_emulator did not exit 0"
done
fd_expect_fail tri_period "triangle PERIOD_MS: '0' is not a period" "$FD" lens --device auto triangle 10 18 0
fd_expect_fail tri_order "triangle: LOW 18 must be below HIGH 10" "$FD" lens --device auto triangle 18 10 100
fd_log "PASS"
