#!/usr/bin/env bash
# `focusdepth eval --out DIR` on the smallest thesis run (the board at 2 and 4 m, the three objects): the tables as
# CSV (header, one row per distance / object, the thesis's figures in their own columns, the same numbers as the
# printed table) and accuracy.png (decodes, its size, drawn: ours in blue and the thesis in orange). Progress: eval's
# (forced with FOCUSDEPTH_PROGRESS=1) counts every plane of its sweeps; render's is on a pty (script) and through a
# pipe when forced, and none on stderr when it is not a terminal.
source "$(dirname "$0")/cli_lib.sh"
cli_init "$@"
unset FOCUSDEPTH_PROGRESS  # each run below sets it as it needs

FOCUSDEPTH_PROGRESS=1 "$FD" eval --thesis --board-distances 2,4 --threads 2 --out "$T/e" >"$T/eval.txt" \
  2>"$T/eval.err" || { cat "$T/eval.err" >&2; cli_fail "eval --out failed"; exit 1; }
cat "$T/eval.txt" >&2
# 2 distances x 191 planes, then the three objects' 191.
grep -qa $'\reval: checkerboard, 2 distances: planes  382/382  100 %' "$T/eval.err" &&
  grep -qa $'\reval: three objects: planes  191/191  100 %' "$T/eval.err" ||
  cli_fail "eval's progress: $(tr '\r' '\n' < "$T/eval.err" | tail -4)"
grep -q "planes" "$T/eval.txt" && grep -qa $'\r' "$T/eval.txt" && cli_fail "progress on stdout"
ls "$T/e" >&2
"$PY" - "$T" <<'PY' || cli_fail "eval CSV / plot checks"
import csv, re, sys
import cv2, numpy as np
t = sys.argv[1]
fails = []
def check(ok, what):
    if not ok: fails.append(what)

board = list(csv.reader(open(f'{t}/e/checkerboard.csv')))
check(board[0] == ['distance_m', 'dof_near_m', 'dof_far_m', 'coverage_pct', 'avg_cm', 'std_cm', 'error_pct',
                   'thesis_table', 'thesis_coverage_pct', 'thesis_avg_cm', 'thesis_std_cm', 'thesis_error_pct',
                   'error_below_thesis'], f'checkerboard header {board[0]}')
check([r[0] for r in board[1:]] == ['2.00', '4.00'], f'checkerboard rows {[r[0] for r in board[1:]]}')
# Table B.1's rows at 2 m and 4 m (thesis_results.cpp), in the thesis columns.
check(board[1][7:12] == ['B.1', '20.50', '185.15', '41.79', '7.42'], f'thesis at 2 m {board[1][7:12]}')
check(board[2][7:12] == ['B.1', '40.87', '388.11', '71.84', '2.97'], f'thesis at 4 m {board[2][7:12]}')
# Ours: the printed table's figures for the same distance.
text = open(f'{t}/eval.txt').read()
for row in board[1:]:
    cm = round(float(row[0]) * 100)
    m = re.search(rf'^\s*{cm} cm \|[^|]*\|\s*([\d.]+) %\s+([\d.]+) cm\s+([\d.]+) cm\s+([\d.]+) %', text, re.M)
    check(m is not None and list(m.groups()) == row[3:7], f'{cm} cm: csv {row[3:7]} vs printed {m and m.groups()}')
    check(row[12] in ('yes', 'no'), f'{cm} cm: error_below_thesis {row[12]}')

objects = list(csv.reader(open(f'{t}/e/three_objects.csv')))
check(objects[0][:3] == ['object_m', 'run', 'planes'] and objects[0][7] == 'thesis_run', f'objects header {objects[0]}')
check([r[0] for r in objects[1:]] == ['1.00', '2.00', '4.00'], f'objects rows {[r[0] for r in objects[1:]]}')
check(objects[1][7:12] == ['heisenberg_200', '13.65', '103.13', '22.84', '3.13'], f'thesis 1 m object {objects[1][7:]}')
check(all(r[2] == '191' for r in objects[1:]), 'objects: the 191-plane sweep')

img = cv2.imread(f'{t}/e/accuracy.png')
check(img is not None and img.shape == (760, 960, 3), f'accuracy.png shape {None if img is None else img.shape}')
if img is not None:
    b, g, r = [img[:, :, i].astype(int) for i in range(3)]
    ours = ((b > 150) & (r < 60) & (g > 70) & (g < 130)).sum()    # BGR (180, 100, 30)
    thesis = ((r > 200) & (b < 60) & (g > 100) & (g < 160)).sum()  # BGR (20, 130, 240)
    check(ours > 300 and thesis > 300, f'accuracy.png: {ours} blue, {thesis} orange pixels')
    check((img < 250).any(axis=2).mean() > 0.03, 'accuracy.png is nearly blank')
print('\n'.join(fails), file=sys.stderr)
sys.exit(1 if fails else 0)
PY
[[ ! -e "$T/e/hci14.csv" ]] || cli_fail "--thesis alone wrote hci14.csv"

# A bad --out is one message before any sweep runs.
touch "$T/file"
rc=0; "$FD" eval --thesis --board-distances 2 --out "$T/file" >/dev/null 2>"$T/err" || rc=$?
[[ $rc -eq 2 && $(wc -l < "$T/err") -eq 1 ]] && grep -qF "$T/file" "$T/err" || cli_fail "--out FILE: exit $rc, $(cat "$T/err")"

# Progress on a terminal: script gives render a pty; the line is redrawn with \r and ends complete.
cli_write_two_plane_scene "$T/scene.yaml"
script -qec "'$FD' render '$T/scene.yaml' -o '$T/r' --plan uniform_diopters --frames 12" \
  /dev/null >"$T/pty.txt" </dev/null || cli_fail "render on a pty failed: $(cat "$T/pty.txt")"
grep -qa $'\rrender: frames  12/12  100 %' "$T/pty.txt" || cli_fail "no progress on the pty: $(cat -A "$T/pty.txt")"
# Without a terminal: nothing on stderr; forced through a pipe: the same line.
"$FD" render "$T/scene.yaml" -o "$T/r2" --plan uniform_diopters --frames 12 >/dev/null 2>"$T/quiet.err"
[[ ! -s "$T/quiet.err" ]] || cli_fail "render wrote progress to a file: $(cat -A "$T/quiet.err")"
FOCUSDEPTH_PROGRESS=1 "$FD" render "$T/scene.yaml" -o "$T/r3" --plan uniform_diopters --frames 12 2>&1 >/dev/null |
  cat >"$T/forced.err"
grep -qa $'\rrender: frames  12/12  100 %' "$T/forced.err" || cli_fail "FOCUSDEPTH_PROGRESS=1: $(cat -A "$T/forced.err")"
[[ $(tail -c1 "$T/forced.err" | od -An -c | tr -d ' ') == '\n' ]] || cli_fail "the progress line does not end the line"

[[ $FAILS -eq 0 ]] || { cli_log "$FAILS check(s) failed"; exit 1; }
cli_log "eval CSV + accuracy.png ok; progress only on a terminal (or forced)"
