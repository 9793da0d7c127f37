#!/usr/bin/env bash
# Full sweeps end to end over DDS: replay (in place of acquisition) → 2 focus_measure workers → depth_fit; the
# DepthMaps that come back are complete, equal to `focusdepth depth` on the same sweep, and match the scene's ground
# truth where they have depth. Twice: a 30-plane sweep (focus.first_level: auto keeps level 1) and a 10-plane one
# (auto: levels 3-4, window 32, as `focusdepth depth` chooses for it), each with the deployment's sweep: plan.
source "$(dirname "$0")/lib.sh"
fd_init "$@"
FM=$FD_BUILD/services/focus_measure/focus_measure
DF=$FD_BUILD/services/depth_fit/depth_fit
CLI=$FD_BUILD/tools/focusdepth/focusdepth
LOCAL=$FD_SOURCE/deploy/config/local.yaml

THRESHOLD=$(sed -n '/^depth_fit:/,/^[a-z]/s/^  threshold: *\([^ ]*\).*/\1/p' "$LOCAL")
[[ -n $THRESHOLD ]] || fd_fail "no depth_fit.threshold in $LOCAL"
METHOD=$(sed -n '/^depth_fit:/,/^[a-z]/s/^  method: *\([^ ]*\).*/\1/p' "$LOCAL")
[[ -n $METHOD ]] || fd_fail "no depth_fit.method in $LOCAL"
# The offline run is given the workers' focus settings; local.yaml's focus: block must hold no more than auto.
focus_keys=$(sed -n '/^focus:/,/^[a-z]/s/^  \([a-z_0-9]*\):.*/\1/p' "$LOCAL" | tr '\n' ' ')
[[ $focus_keys == "first_level " ]] || fd_fail "local.yaml focus: has '$focus_keys': pass them to the offline run"
grep -q '^sweep:' "$LOCAL" && fd_fail "local.yaml has a sweep: block; this test appends its own"

# round PLANES LEVEL: one sweep of PLANES planes; the workers must report first_level LEVEL.
round() {
  local planes=$1 level=$2 config="$FD_TMP/deploy_$1.yaml"
  fd_local_deployment "$config"
  fd_sweep_section "$planes" >>"$config"
  "$CLI" render "$FD_SOURCE/deploy/scenes/three_objects.yaml" -o "$FD_TMP/sweep_$planes" --plan depth_of_field \
    --frames "$planes" >/dev/null || fd_fail "render of $planes planes failed"
  fd_start "fm0_$planes" "$FM" --config "$config" --worker-id 0
  fd_start "fm1_$planes" "$FM" --config "$config" --worker-id 1
  fd_start "depth_fit_$planes" "$DF" --config "$config" --png-dir "$FD_TMP/png_$planes"
  local ready
  ready=$(fd_wait_line "$FD_TMP/fm0_$planes.err" "ready" 20) || fd_fail "$planes planes: focus worker not ready"
  fd_log "$planes planes: $ready"
  [[ $ready == *"first_level auto: $level "* ]] || fd_fail "$planes planes: workers chose '$ready', want level $level"
  local window=12  # the focus module's default, unless auto raised it
  [[ $ready =~ window\ ([0-9]+) ]] && window=${BASH_REMATCH[1]}
  mkdir -p "$FD_TMP/maps_$planes"
  "$CLI" replay "$FD_TMP/sweep_$planes/sweep.yaml" --workers 2 --sweeps 3 --save-depth "$FD_TMP/maps_$planes" \
    --require-complete >"$FD_TMP/replay_$planes.out" 2>"$FD_TMP/replay_$planes.err" \
    || { cat "$FD_TMP/replay_$planes.out" "$FD_TMP/replay_$planes.err" >&2; fd_fail "replay of $planes planes"; }
  cat "$FD_TMP/replay_$planes.out" >&2
  grep -q "depth maps 3 complete, 0 incomplete, 0 missing; frames lost 0" "$FD_TMP/replay_$planes.out" \
    || fd_fail "$planes planes: maps lost"

  # The same sweep offline (focusdepth depth: same focus measure, method, accumulator, threshold and end-peak rule,
  # no DDS) must give the same map, and both must match the ground truth inside the sweep's range (the backdrop at
  # 12 m is beyond the 10 m far plane). depth_fit.method auto lets the CLI choose by the same rule (depth_method.hpp);
  # the focus settings are the workers', not the CLI's few-frame defaults.
  local method_args=()
  [[ $METHOD == auto ]] || method_args=(--method "$METHOD")
  "$CLI" depth "$FD_TMP/sweep_$planes/sweep.yaml" -o "$FD_TMP/offline_$planes" "${method_args[@]}" \
    --first-level "$level" --window "$window" --level2-weight 0.25 --threshold "$THRESHOLD" \
    >"$FD_TMP/offline_$planes.out" || fd_fail "$planes planes: offline depth failed"
  head -1 "$FD_TMP/offline_$planes.out" >&2
  /usr/bin/python3 - "$FD_TMP/maps_$planes/depth_3.tiff" "$FD_TMP/offline_$planes/depth.tiff" \
    "$FD_TMP/sweep_$planes/gt_depth.tiff" "$planes" <<'PY' || fd_fail "$planes planes: DDS depth map wrong"
import sys, cv2, numpy as np
dds, offline, gt = (cv2.imread(p, cv2.IMREAD_UNCHANGED) for p in sys.argv[1:4])
size = (dds.shape[1], dds.shape[0])  # the focus-measure grid; the others are sampled at its cells
offline = cv2.resize(offline, size, interpolation=cv2.INTER_NEAREST)
gt = cv2.resize(gt, size, interpolation=cv2.INTER_NEAREST)
same = np.isclose(dds, offline, rtol=0, atol=1e-4) | (np.isnan(dds) & np.isnan(offline))
ok = np.isfinite(dds) & (gt <= 10.0)
rel = np.abs(dds[ok] - gt[ok]) / gt[ok]
print(f"{sys.argv[4]} planes: DDS = offline in {same.mean():.4f} of cells; vs ground truth ({ok.sum()} cells in "
      f"range): median relative error {np.median(rel):.3f}, within 10 % {np.mean(rel < 0.10):.2f}", file=sys.stderr)
sys.exit(0 if same.mean() > 0.99 and ok.sum() > 0.1 * dds.size and np.median(rel) < 0.05
         and np.mean(rel < 0.10) > 0.6 else 1)
PY
  fd_stop "depth_fit_$planes" || fd_fail "$planes planes: depth_fit did not exit cleanly on SIGTERM"
  fd_stop "fm0_$planes" || fd_fail "$planes planes: focus_measure 0 did not exit cleanly"
  fd_stop "fm1_$planes" || fd_fail "$planes planes: focus_measure 1 did not exit cleanly"
  ls "$FD_TMP/png_$planes"/depth_000003.png >/dev/null || fd_fail "$planes planes: no colour depth map written"
}

round 30 1
round 10 3
fd_log "PASS"
