#!/usr/bin/env bash
# depth_fit.method over DDS: with `method: model`, a 10-plane sweep with focus distances comes back as a model map
# (ServiceHealth counter maps_model), and the same sweep without distances is refused, not fitted another way:
# no DepthMap, ServiceHealth last_error names the method and sweep, sweeps_refused=1, its 10 measures dropped.
source "$(dirname "$0")/lib.sh"
fd_init "$@"
CLI=$FD_BUILD/tools/focusdepth/focusdepth
mkdir -p "$FD_TMP/config"
ln -s "$FD_SOURCE/deploy/dds" "$FD_TMP/dds"  # local.yaml's profile_file is relative to it
CONFIG=$FD_TMP/config/model.yaml
sed -E 's/^(  method:) auto /\1 model /' "$FD_SOURCE/deploy/config/local.yaml" >"$CONFIG"
grep -qE '^  method: model ' "$CONFIG" || fd_fail "could not set depth_fit.method: model"

"$CLI" render "$FD_SOURCE/deploy/scenes/three_objects.yaml" -o "$FD_TMP/sweep" --plan depth_of_field --frames 10 \
  >/dev/null || fd_fail "render failed"
sed -E 's/, focus_distance_m: [-0-9.e+]+//' "$FD_TMP/sweep/sweep.yaml" >"$FD_TMP/sweep/no_distances.yaml"
grep -q focus_distance_m "$FD_TMP/sweep/no_distances.yaml" && fd_fail "distances not removed"

fd_start fm0 "$FD_BUILD/services/focus_measure/focus_measure" --config "$CONFIG" --worker-id 0
fd_start depth_fit "$FD_BUILD/services/depth_fit/depth_fit" --config "$CONFIG"
fd_start sink "$FD_BUILD/tools/fake_camera/frame_sink" --config "$CONFIG" --worker-id 9 --health depth_fit
fd_wait_line "$FD_TMP/depth_fit.err" 'ready \(method model\)' 20 >/dev/null || fd_fail "depth_fit not ready with model"
"$CLI" replay "$FD_TMP/sweep/sweep.yaml" "$FD_TMP/sweep/no_distances.yaml" --config "$CONFIG" --workers 1 --wait 5 \
  --print-maps >"$FD_TMP/replay.out" 2>"$FD_TMP/replay.err" || true
cat "$FD_TMP/replay.out" >&2
grep -qE '^sweep 1: 10/10 frames,' "$FD_TMP/replay.out" || fd_fail "no complete map for the sweep with distances"
grep -qE '^sweep 2:' "$FD_TMP/replay.out" && fd_fail "a map for the sweep without distances"
fd_wait_line "$FD_TMP/sink.out" '^health_counters service=depth_fit .*maps_model=1 .*sweeps_refused=1 measures_dropped=10 ' 10 \
  >&2 || fd_fail "depth_fit's counters do not show 1 model map and 1 refused sweep of 10 measures"
fd_wait_line "$FD_TMP/sink.out" '^health service=depth_fit .*sweep 2 SweepInfo: refused, depth_fit.method model: .*focus distance' 5 \
  >&2 || fd_fail "last_error does not name the refused sweep"
fd_stop depth_fit || fd_fail "depth_fit did not exit cleanly"
fd_stop fm0 || fd_fail "focus_measure did not exit cleanly"
fd_log "PASS"
