#!/usr/bin/env bash
# focusdepth sweep-modes on a short sweep (40 planes, target at 2 m): the stepped mode's rate is the plane period
# it models (PwDA's 10 bytes at 115200 baud + 5 ms settle + 0.5 ms exposure = 157 fps), the continuous mode runs at
# the camera's rate, its depth is as close as the stepped one's, and a mis-estimated lens lag shows as a larger error.
source "$(dirname "$0")/lib.sh"
fd_init "$@"
FD=$FD_BUILD/tools/focusdepth/focusdepth
[[ -x $FD ]] || fd_fail "missing $FD"
"$FD" --help | grep -q '^  sweep-modes' || fd_fail "focusdepth was built without sweep-modes"
"$FD" sweep-modes --planes 40 --distances 2 --lag-error-ms 0.5 >"$FD_TMP/out" 2>&1 || fd_fail "$(cat "$FD_TMP/out")"
cat "$FD_TMP/out" >&2
/usr/bin/python3 - "$FD_TMP/out" <<'PY' || fd_fail "sweep-modes figures wrong"
import re, sys
rows = {}
for line in open(sys.argv[1]):
    m = re.match(r"(stepped|continuous(?:, lag off \S+ ms)?) +([\d.]+) +([\d.]+) +([\d.]+) +([\d.]+) +([\d.]+) +([\d.]+) +([\d.]+)", line)
    if m:
        rows[m.group(1)] = [float(v) for v in m.groups()[1:]]
assert set(rows) == {"stepped", "continuous", "continuous, lag off +0.50 ms"}, rows
step, cont, off = rows["stepped"], rows["continuous"], rows["continuous, lag off +0.50 ms"]
assert abs(step[1] - 157.0) < 0.5 and abs(cont[1] - 1000.0) < 0.5, (step, cont)
assert abs(cont[2] - 40.0) < 0.1, cont  # 40 frames at 1000 fps
assert step[6] > 50 and cont[6] > 50, "coverage"
assert cont[5] < 2.0 and step[5] < 2.0, (step, cont)          # error %
assert off[5] > cont[5] + 1.0, (off, cont)                    # the lag matters
PY
fd_log "PASS"
