#!/usr/bin/env bash
# `focusdepth eval --hci14 DIR` on a small stack laid out like HCI14 (frames without focus distances, gt_index.tiff
# in frame-index units): the table names the scene and reports a high correlation (two planes; only the pixels
# whose window straddles the boundary disagree); a missing folder is one
# clear message with exit code 2.
source "$(dirname "$0")/cli_lib.sh"
cli_init "$@"

cli_write_two_plane_scene "$T/scene.yaml"
"$FD" render "$T/scene.yaml" -o "$T/r" --plan uniform_diopters --frames 12 >/dev/null
mkdir -p "$T/stacks/twoplanes"
"$PY" - "$T" <<'PY'
import sys, shutil, re, cv2, numpy as np
t = sys.argv[1]
s = open(f'{t}/r/sweep.yaml').read()
d = [float(x) for x in re.findall(r'focus_distance_m: ([0-9.]+)', s)]
lines = ['frames:']
for i in range(len(d)):
    shutil.copy(f'{t}/r/frame_{i+1:03d}.png', f'{t}/stacks/twoplanes/f{i+1:02d}.png')
    lines.append(f'  - {{file: f{i+1:02d}.png, index: {i+1}}}')
open(f'{t}/stacks/twoplanes/sweep.yaml', 'w').write('\n'.join(lines) + '\n')
gt = cv2.imread(f'{t}/r/gt_depth.tiff', cv2.IMREAD_UNCHANGED)
# in-focus index: the planes are uniform in diopters, so interpolate 1/depth linearly between them
p = np.array([1 / x for x in d])
idx = 1 + (p[0] - 1 / gt) / (p[0] - p[-1]) * (len(d) - 1)
cv2.imwrite(f'{t}/stacks/twoplanes/gt_index.tiff', idx.astype(np.float32))
PY
"$FD" eval --hci14 "$T/stacks" > "$T/eval.txt"
cat "$T/eval.txt" >&2
line=$(grep "^twoplanes" "$T/eval.txt") || cli_fail "no row for the scene"
corr=$(echo "$line" | awk -F'|' '{print $2}' | awk '{print $1}')
"$PY" -c "import sys; sys.exit(0 if float('$corr') > 0.9 else 1)" || cli_fail "correlation $corr, want > 0.9"
grep -q "SML 9x9 argmax (peer)" "$T/eval.txt" || cli_fail "peer rows missing"
grep -q "^Checkerboard" "$T/eval.txt" && cli_fail "--hci14 alone must not run the thesis part"

# Leave-one-out: each held-out stack's setting chosen on the others (two copies here, so each fold trains on one).
mkdir -p "$T/loo" && cp -r "$T/stacks/twoplanes" "$T/loo/a" && cp -r "$T/stacks/twoplanes" "$T/loo/b"
"$FD" eval --hci14 "$T/loo" --leave-one-out --threads 2 --out "$T/loo_out" > "$T/loo.txt" ||
  cli_fail "--leave-one-out failed"
line=$(grep "^mean held-out" "$T/loo.txt") || cli_fail "no held-out mean: $(cat "$T/loo.txt")"
loo_corr=$(echo "$line" | awk -F'|' '{print $3}' | awk '{print $1}')
"$PY" -c "import sys; sys.exit(0 if float('$loo_corr') > 0.9 else 1)" || cli_fail "held-out correlation $loo_corr"
[[ $(grep -c "^[ab] " "$T/loo.txt") -eq 2 ]] || cli_fail "want one fold per stack: $(cat "$T/loo.txt")"
grep -q "^held-out, only   | --filter median:" "$T/loo.txt" || cli_fail "no fixed-filter rows: $(cat "$T/loo.txt")"
# The grid's CSV: a full-coverage row for every setting on each stack, the filtered settings among them.
csv="$T/loo_out/hci14_loo.csv"
[[ -f $csv ]] || cli_fail "--out with --leave-one-out wrote no hci14_loo.csv"
[[ $(grep -c ",a,none," "$csv") -eq $(grep -c ",b,none," "$csv") && $(grep -c ",a,none," "$csv") -gt 100 ]] ||
  cli_fail "hci14_loo.csv: $(grep -c ",a,none," "$csv") rows for a, $(grep -c ",b,none," "$csv") for b"
grep -q "^lapm w9 median:5,median:5,a,none," "$csv" || cli_fail "hci14_loo.csv lacks lapm w9 median:5 on a"
for chosen in "--window 9" "--filter median:3"; do  # valid values: the grid chooses them itself
  rc=0; "$FD" eval --hci14 "$T/loo" --leave-one-out $chosen >/dev/null 2>"$T/err" || rc=$?
  [[ $rc -eq 2 ]] && grep -q -- "chooses ${chosen% *} itself" "$T/err" ||
    cli_fail "--leave-one-out $chosen: exit $rc, $(cat "$T/err")"
done
rc=0; "$FD" eval --hci14 "$T/stacks" --leave-one-out >/dev/null 2>"$T/err" || rc=$?
[[ $rc -eq 2 ]] && grep -q "at least two" "$T/err" || cli_fail "one stack: exit $rc, $(cat "$T/err")"

rc=0; "$FD" eval --hci14 "$T/none" >/dev/null 2>"$T/err" || rc=$?
[[ $rc -eq 2 && $(wc -l < "$T/err") -eq 1 ]] || cli_fail "missing HCI14 folder: exit $rc, $(cat "$T/err")"
grep -qF "$T/none: HCI14 folder not found" "$T/err" || cli_fail "missing HCI14 folder: message $(cat "$T/err")"
rc=0; "$FD" eval --thesis --seed x1 >/dev/null 2>"$T/err" || rc=$?
[[ $rc -eq 2 && $(wc -l < "$T/err") -eq 1 ]] || cli_fail "bad --seed: exit $rc, $(cat "$T/err")"
grep -q -- "--seed" "$T/err" || cli_fail "bad --seed: message $(cat "$T/err")"
# The simulator options: a bad PSF, optics file or board distance is one line naming it, exit 2.
for bad in "--psf disk" "--psf measured" "--optics $T/none.yaml" "--breathing maybe" "--board-distances 1,x"; do
  rc=0; "$FD" eval --thesis $bad >/dev/null 2>"$T/err" || rc=$?
  [[ $rc -eq 2 && $(wc -l < "$T/err") -eq 1 ]] || cli_fail "eval $bad: exit $rc, $(cat "$T/err")"
  grep -q -- "${bad%% *}\|none.yaml" "$T/err" || cli_fail "eval $bad: message $(cat "$T/err")"
done
[[ $FAILS -eq 0 ]] || { cli_log "$FAILS check(s) failed"; exit 1; }
cli_log "eval HCI14 layout ok (correlation $corr)"
