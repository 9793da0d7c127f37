#!/usr/bin/env bash
# A full sweep end to end over DDS: replay (in place of acquisition) → 2 focus_measure workers → depth_fit; the
# DepthMap that comes back is complete and matches the scene's ground truth where it has depth.
source "$(dirname "$0")/lib.sh"
fd_init "$@"
FM=$FD_BUILD/services/focus_measure/focus_measure
DF=$FD_BUILD/services/depth_fit/depth_fit
CLI=$FD_BUILD/tools/focusdepth/focusdepth
CONFIG=$FD_SOURCE/deploy/config/local.yaml

"$CLI" render "$FD_SOURCE/deploy/scenes/three_objects.yaml" -o "$FD_TMP/sweep" --plan depth_of_field --frames 30 \
  >/dev/null || fd_fail "render failed"
fd_start fm0 "$FM" --config "$CONFIG" --worker-id 0
fd_start fm1 "$FM" --config "$CONFIG" --worker-id 1
fd_start depth_fit "$DF" --config "$CONFIG" --png-dir "$FD_TMP/png"
mkdir -p "$FD_TMP/maps"
"$CLI" replay "$FD_TMP/sweep/sweep.yaml" --workers 2 --sweeps 3 --save-depth "$FD_TMP/maps" --require-complete \
  >"$FD_TMP/replay.out" 2>"$FD_TMP/replay.err" || { cat "$FD_TMP/replay.out" "$FD_TMP/replay.err" >&2; fd_fail "replay"; }
cat "$FD_TMP/replay.out" >&2
grep -q "depth maps 3 complete, 0 incomplete, 0 missing; frames lost 0" "$FD_TMP/replay.out" || fd_fail "maps lost"

# The same sweep offline (focusdepth depth: same focus measure, method, accumulator and threshold, no DDS; depth_fit
# does not apply the CLI's end-peak rule) must give the same map, and
# both must match the ground truth inside the sweep's range (the backdrop at 12 m is beyond the 10 m far plane).
# depth_fit.method auto lets the CLI choose by the same rule (depth_method.hpp: the sweep has distances and optics);
# the focus window and level-2 weight are the workers' (local.yaml has no focus: block: the defaults), not the
# CLI's wider few-frame ones.
THRESHOLD=$(sed -n '/^depth_fit:/,/^[a-z]/s/^  threshold: *\([^ ]*\).*/\1/p' "$CONFIG")
[[ -n $THRESHOLD ]] || fd_fail "no depth_fit.threshold in $CONFIG"
METHOD=$(sed -n '/^depth_fit:/,/^[a-z]/s/^  method: *\([^ ]*\).*/\1/p' "$CONFIG")
[[ -n $METHOD ]] || fd_fail "no depth_fit.method in $CONFIG"
grep -q '^focus:' "$CONFIG" && fd_fail "$CONFIG has a focus: block: pass its window/level2_weight to the offline run"
method_args=()
[[ $METHOD == auto ]] || method_args=(--method "$METHOD")
"$CLI" depth "$FD_TMP/sweep/sweep.yaml" -o "$FD_TMP/offline" "${method_args[@]}" --window 12 --level2-weight 0.25 \
  --threshold "$THRESHOLD" --keep-end-peaks >"$FD_TMP/offline.out" || fd_fail "offline depth failed"
grep -m1 -i "method" "$FD_TMP/offline.out" >&2 || true
/usr/bin/python3 - "$FD_TMP/maps/depth_3.tiff" "$FD_TMP/offline/depth.tiff" "$FD_TMP/sweep/gt_depth.tiff" <<'PY' \
  || fd_fail "DDS depth map wrong"
import sys, cv2, numpy as np
dds, offline, gt = (cv2.imread(p, cv2.IMREAD_UNCHANGED) for p in sys.argv[1:4])
size = (dds.shape[1], dds.shape[0])  # the focus-measure grid; the others are sampled at its cells
offline = cv2.resize(offline, size, interpolation=cv2.INTER_NEAREST)
gt = cv2.resize(gt, size, interpolation=cv2.INTER_NEAREST)
same = np.isclose(dds, offline, rtol=0, atol=1e-4) | (np.isnan(dds) & np.isnan(offline))
ok = np.isfinite(dds) & (gt <= 10.0)
rel = np.abs(dds[ok] - gt[ok]) / gt[ok]
print(f"DDS = offline in {same.mean():.4f} of cells; vs ground truth ({ok.sum()} cells in range): "
      f"median relative error {np.median(rel):.3f}, within 10 % {np.mean(rel < 0.10):.2f}", file=sys.stderr)
sys.exit(0 if same.mean() > 0.99 and ok.sum() > 0.1 * dds.size and np.median(rel) < 0.05
         and np.mean(rel < 0.10) > 0.6 else 1)
PY
fd_stop depth_fit || fd_fail "depth_fit did not exit cleanly on SIGTERM"
fd_stop fm0 || fd_fail "focus_measure 0 did not exit cleanly"
fd_stop fm1 || fd_fail "focus_measure 1 did not exit cleanly"
ls "$FD_TMP/png"/depth_000003.png >/dev/null || fd_fail "no colour depth map written"
fd_log "PASS"
