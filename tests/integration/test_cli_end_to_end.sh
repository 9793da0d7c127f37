#!/usr/bin/env bash
# render → depth on a two-plane scene at known distances: the median depth over each plane's region (from the
# ground truth) is within 3 % of the truth, with and without a threshold; and the outputs are all there.
source "$(dirname "$0")/cli_lib.sh"
cli_init "$@"

cli_write_two_plane_scene "$T/scene.yaml"
"$FD" render "$T/scene.yaml" -o "$T/sweep" >"$T/render.log"
"$FD" depth "$T/sweep/sweep.yaml" -o "$T/depth" >"$T/depth.log"
"$FD" depth "$T/sweep/sweep.yaml" -o "$T/depth_t" --threshold fixed:0.05 >"$T/depth_t.log"
cat "$T/render.log" "$T/depth.log" >&2
for f in depth.tiff confidence.tiff sigma2.tiff depth.png all_in_focus.png depth.yaml; do
  [[ -s "$T/depth/$f" ]] || cli_fail "depth output $f missing"
done
grep -q "units: m" "$T/depth/depth.yaml" || cli_fail "depth.yaml does not say metres"
grep -q "focus_distance_m" "$T/sweep/sweep.yaml" || cli_fail "sweep.yaml has no focus distances"
grep -q "optics:" "$T/sweep/sweep.yaml" || cli_fail "sweep.yaml has no optics block"
[[ $(ls "$T/sweep"/frame_*.png | wc -l) -eq 191 ]] || cli_fail "default plan should give 191 frames (5 cm, 0.5-10 m)"

"$PY" - "$T" <<'PY' || FAILS=$((FAILS + 1))
import sys, cv2, numpy as np
t = sys.argv[1]
gt = cv2.imread(f'{t}/sweep/gt_depth.tiff', cv2.IMREAD_UNCHANGED)
ok = True
for run in ('depth', 'depth_t'):
    d = cv2.imread(f'{t}/{run}/depth.tiff', cv2.IMREAD_UNCHANGED)
    assert d.dtype == np.float32 and d.shape == gt.shape, (d.dtype, d.shape, gt.shape)
    for truth in (1.0, 2.5):
        region = np.abs(gt - truth) < 1e-4
        # keep away from the boundary between the planes, where the window sees both
        region = cv2.erode(region.astype(np.uint8), np.ones((9, 9), np.uint8)).astype(bool)
        known = region & np.isfinite(d)
        med = float(np.median(d[known])) if known.any() else float('nan')
        err = abs(med - truth) / truth
        print(f'{run}: plane at {truth} m: median {med:.3f} m over {known.sum()} of {region.sum()} px, error {100*err:.2f} %')
        if not (err < 0.03 and known.sum() > 0.2 * region.sum()):
            ok = False
if not ok:
    sys.exit('median depth off by more than 3 % (or too few pixels)')
PY
[[ $FAILS -eq 0 ]] || { cli_log "$FAILS check(s) failed"; exit 1; }
cli_log "end-to-end depth within 3 % on both planes"
