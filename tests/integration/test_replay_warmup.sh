#!/usr/bin/env bash
# replay --warmup N: N sweeps go out first (the first ids), their maps are printed as warm-up and left out of every
# figure; the measured sweeps are reported as without a warm-up and the result line says warmup=N.
source "$(dirname "$0")/lib.sh"
fd_init "$@"
CLI=$FD_BUILD/tools/focusdepth/focusdepth
config=$FD_TMP/deploy.yaml
fd_local_deployment "$config" -e "/^depth_fit:/,/^[a-z]/s/^(  method:) *[a-z]+/\1 heisenberg/"
"$CLI" render "$FD_SOURCE/deploy/scenes/three_objects.yaml" -o "$FD_TMP/sweep" --plan depth_of_field --frames 10 \
  >/dev/null || fd_fail "render failed"
fd_start fm0 "$FD_BUILD/services/focus_measure/focus_measure" --config "$config" --worker-id 0
fd_start depth_fit "$FD_BUILD/services/depth_fit/depth_fit" --config "$config"
fd_wait_line "$FD_TMP/fm0.err" "ready" 20 >/dev/null || fd_fail "focus worker not ready"
fd_wait_line "$FD_TMP/depth_fit.err" "ready" 20 >/dev/null || fd_fail "depth_fit not ready"

out=$FD_TMP/replay.out
"$CLI" replay "$FD_TMP/sweep/sweep.yaml" --config "$config" --workers 1 --sweeps 2 --warmup 2 --rate 200 \
  --first-sweep-id 11 --print-maps --require-complete >"$out" 2>"$FD_TMP/replay.err" \
  || { cat "$out" "$FD_TMP/replay.err" >&2; fd_fail "replay --warmup 2 failed"; }
cat "$out" >&2
for id in 11 12; do grep -q "^sweep $id (warm-up): 10/10 frames" "$out" || fd_fail "sweep $id not printed as warm-up"; done
for id in 13 14; do grep -q "^sweep $id: 10/10 frames" "$out" || fd_fail "sweep $id not printed as measured"; done
grep -q "^replay: 2 sweeps, 20 of 20 frames sent" "$out" || fd_fail "the warm-up's frames counted"
grep -q "depth maps 2 complete, 0 incomplete, 0 missing; frames lost 0" "$out" || fd_fail "the warm-up's maps counted"
grep -qE "^replay: result workers=1 rate=200 fps=[0-9.]+ lost=0 incomplete=0 .* warmup=2$" "$out" \
  || fd_fail "result line without warmup=2"
fd_stop depth_fit || fd_fail "depth_fit did not exit cleanly"
fd_stop fm0 || fd_fail "focus_measure did not exit cleanly"
fd_log "PASS"
