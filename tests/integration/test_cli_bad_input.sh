#!/usr/bin/env bash
# Bad input to `focusdepth depth` / `render`: one message naming the file (and key or frame), exit 2, no output.
source "$(dirname "$0")/cli_lib.sh"
cli_init "$@"

cli_write_two_plane_scene "$T/scene.yaml"
"$FD" render "$T/scene.yaml" -o "$T/good" --plan uniform_diopters --frames 8 >/dev/null
[[ -f "$T/good/sweep.yaml" && -f "$T/good/frame_008.png" ]] || { cli_log "FAIL: render produced no sweep"; exit 1; }

# variant NAME: a copy of the good sweep to break
variant() { rm -rf "$T/$1"; cp -r "$T/good" "$T/$1"; echo "$T/$1"; }

d=$(variant missing_frame); rm "$d/frame_004.png"
expect_input_error missing_frame "$d/sweep.yaml" "frame_004.png" "does not exist" -- "$FD" depth "$d/sweep.yaml"

d=$(variant unreadable_frame); echo "not a png" > "$d/frame_005.png"
expect_input_error unreadable_frame "frame_005.png" "cannot decode" -- "$FD" depth "$d/sweep.yaml"

# Frames are decoded ahead of the measure: with two bad frames, the first is the one reported (the sequential order),
# never the later one the decoder reached first; the last frame bad still stops the run before any output.
d=$(variant two_bad_frames); echo "not a png" > "$d/frame_003.png"; echo "not a png either" > "$d/frame_004.png"
expect_input_error two_bad_frames "frame_003.png" "cannot decode" -- "$FD" depth "$d/sweep.yaml"
grep -qF "frame_004" "$T/err_two_bad_frames" && cli_fail "two_bad_frames: names the later frame: $(cat "$T/err_two_bad_frames")"
d=$(variant last_frame_bad); echo "not a png" > "$d/frame_008.png"
expect_input_error last_frame_bad "frame_008.png" "cannot decode" -- "$FD" depth "$d/sweep.yaml"

d=$(variant frame_size); "$PY" -c "import cv2, numpy as np; cv2.imwrite('$d/frame_006.png', np.zeros((60, 80), np.uint8))"
expect_input_error frame_size "frame_006.png" "80×60" "160×120" "frame_001.png" -- "$FD" depth "$d/sweep.yaml"

d=$(variant too_few); "$PY" - "$d/sweep.yaml" <<'PY'
import sys
p = sys.argv[1]; lines = open(p).read().splitlines()
frames = [l for l in lines if l.strip().startswith('- {file')]
open(p, 'w').write('frames:\n' + '\n'.join(frames[:2]) + '\n')
PY
expect_input_error too_few "$d/sweep.yaml" "at least 3 frames" -- "$FD" depth "$d/sweep.yaml"

d=$(variant duplicate_distance); "$PY" - "$d/sweep.yaml" <<'PY'
import re, sys
p = sys.argv[1]; s = open(p).read()
d2 = re.search(r'frame_002.png, index: 2, focus_distance_m: ([0-9.]+)', s).group(1)
s = re.sub(r'(frame_003.png, index: 3, focus_distance_m: )[0-9.]+', r'\g<1>' + d2, s)
open(p, 'w').write(s)
PY
expect_input_error duplicate_distance "$d/sweep.yaml" "frames[2].focus_distance_m" "duplicate focus distance" "frame_003.png" -- "$FD" depth "$d/sweep.yaml"

d=$(variant non_monotonic); "$PY" - "$d/sweep.yaml" <<'PY'
import re, sys
p = sys.argv[1]; s = open(p).read()
s = re.sub(r'(frame_005.png, index: 5, focus_distance_m: )[0-9.]+', r'\g<1>0.6', s)
open(p, 'w').write(s)
PY
expect_input_error non_monotonic "$d/sweep.yaml" "frames[4].focus_distance_m" "breaks the rising order" "frame_005.png" -- "$FD" depth "$d/sweep.yaml"

d=$(variant unknown_key); sed -i 's/frame_002.png, index: 2,/frame_002.png, index: 2, exposure: 3,/' "$d/sweep.yaml"
expect_input_error unknown_key "$d/sweep.yaml" "frames[1].exposure: unknown key" "frame_002.png" -- "$FD" depth "$d/sweep.yaml"

d=$(variant wrong_type); sed -i 's/frame_007.png, index: 7,/frame_007.png, index: seven,/' "$d/sweep.yaml"
expect_input_error wrong_type "$d/sweep.yaml" "frames[6].index" "expected an integer" "frame_007.png" -- "$FD" depth "$d/sweep.yaml"

d=$(variant bad_optics); sed -i 's/focal_length_mm: /focal_length_mm: -/' "$d/sweep.yaml"
expect_input_error bad_optics "$d/sweep.yaml" "optics.focal_length_mm" -- "$FD" depth "$d/sweep.yaml"

expect_input_error bad_threshold "--threshold" "fixed:abc" -- "$FD" depth "$T/good/sweep.yaml" --threshold fixed:abc
expect_input_error bad_filter "--filter" "median:4" "median:K" -- "$FD" depth "$T/good/sweep.yaml" --filter median:4
expect_input_error unknown_option "unknown option '--colour'" -- "$FD" depth "$T/good/sweep.yaml" --colour red
expect_input_error missing_sweep "nope.yaml" -- "$FD" depth "$T/nope.yaml"

sed 's/seed: 5/seed: 5\nbrightness: 2/' "$T/scene.yaml" > "$T/bad_scene.yaml"
expect_input_error bad_scene "$T/bad_scene.yaml" "brightness" -- "$FD" render "$T/bad_scene.yaml" --frames 4
expect_input_error bad_plan "--plan" "spiral" -- "$FD" render "$T/scene.yaml" --plan spiral
# README's optics B (R 2.5 mm: a deep depth of field) has 22 depth-of-field planes over 0.5-10 m: 40 frames of
# that plan is one message saying so and what would work, and what it proposes does work.
{ cat "$T/scene.yaml"; echo "optics: {focal_length_mm: 25.2, sensor_distance_mm: 49, lens_separation_mm: 100,"
  echo "         aperture_radius_mm: 2.5, pixel_pitch_um: 4.8, blur_floor_px: 0.6}"; } >"$T/optics_b.yaml"
expect_input_error dof_frames_beyond_plan "--frames 40" "only 22 planes" "R 2.5 mm" "--frames 22 or fewer" \
  "--plan uniform_diopters --frames 40" -- "$FD" render "$T/optics_b.yaml" --plan depth_of_field --frames 40
for proposed in "depth_of_field --frames 22" "uniform_diopters --frames 40"; do
  read -r plan _ n <<<"$proposed"
  "$FD" render "$T/optics_b.yaml" -o "$T/b_$plan" --plan $plan --frames $n >/dev/null \
    || cli_fail "optics B: the proposed --plan $proposed fails"
  [[ $(ls "$T/b_$plan"/frame_*.png | wc -l) -eq $n ]] || cli_fail "optics B: --plan $proposed: not $n frames"
done

rc=0; "$FD" frobnicate >/dev/null 2>&1 || rc=$?
[[ $rc -eq 2 ]] || cli_fail "unknown command: exit code $rc, want 2"
# grep -q on a pipe would end the help mid-write (SIGPIPE, a failure under pipefail): the text is read whole.
grep -q "usage: focusdepth depth" <<<"$("$FD" depth --help)" || cli_fail "depth --help"
grep -q "eval" <<<"$("$FD" --help)" || cli_fail "focusdepth --help does not list eval"

[[ $FAILS -eq 0 ]] || { cli_log "$FAILS check(s) failed"; exit 1; }
cli_log "all bad-input checks passed"
