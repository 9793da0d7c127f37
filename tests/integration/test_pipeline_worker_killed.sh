#!/usr/bin/env bash
# A focus worker killed mid-run: the replay source drops it from the rotation, the sweeps it held come back as
# incomplete DepthMaps (never as complete ones), and every later sweep is complete on the surviving worker.
source "$(dirname "$0")/lib.sh"
source "$(dirname "$0")/pipeline_lib.sh"
fd_init "$@"
CLI=$FD_BUILD/tools/focusdepth/focusdepth
SWEEPS=16
# The deployment with depth_fit on the streaming Heisenberg method: this test is about losing a worker, and the
# model fit's CPU (auto picks it for 20 frames) on a busy 2-core machine delayed the maps the kill waits for until
# replay had sent everything (then no frame is pending at the killed worker and it is never dropped). 60 fps:
# 16 sweeps take 5.3 s to send, time enough for the kill after sweep 3's map.
CONFIG=$FD_TMP/deploy.yaml
fd_local_deployment "$CONFIG" -e '/^depth_fit:/,/^[a-z]/s/^(  method:) *[a-z]+/\1 heisenberg/'
grep -qE '^  method: heisenberg' "$CONFIG" || fd_fail "could not set depth_fit.method in the test's deployment"

"$CLI" render "$FD_SOURCE/deploy/scenes/three_objects.yaml" -o "$FD_TMP/sweep" --plan depth_of_field --frames 20 \
  >/dev/null || fd_fail "render failed"
fd_start fm0 "$FD_BUILD/services/focus_measure/focus_measure" --config "$CONFIG" --worker-id 0
fd_start fm1 "$FD_BUILD/services/focus_measure/focus_measure" --config "$CONFIG" --worker-id 1
fd_start depth_fit "$FD_BUILD/services/depth_fit/depth_fit" --config "$CONFIG"
fd_start replay "$CLI" replay "$FD_TMP/sweep/sweep.yaml" --workers 2 --window 4 --sweeps "$SWEEPS" --rate 60 --print-maps \
  --worker-timeout 3 --wait 8
fd_wait_line "$FD_TMP/replay.out" '^sweep 3:' 30 >/dev/null || fd_fail "no DepthMap for sweep 3"
fd_kill9 fm1
fd_log "worker 1 killed after $(grep -c '^sweep' "$FD_TMP/replay.out") maps"
end=$((SECONDS + 60))
while fd_alive replay; do
  ((SECONDS < end)) || fd_fail "replay did not finish"
  sleep 0.2
done
cat "$FD_TMP/replay.out" >&2
grep -q "worker 1 dropped" "$FD_TMP/replay.err" || fd_fail "worker 1 was not dropped from the rotation"
summary=$(grep -E '^replay: depth maps' "$FD_TMP/replay.out") || fd_fail "no replay summary"
read -r complete incomplete missing < <(sed -nE 's/.*maps ([0-9]+) complete, ([0-9]+) incomplete, ([0-9]+) missing.*/\1 \2 \3/p' <<<"$summary")
fd_log "complete $complete, incomplete $incomplete, missing $missing of $SWEEPS"
((missing == 0)) || fd_fail "$missing sweeps got no DepthMap"
((complete + incomplete == SWEEPS)) || fd_fail "maps do not add up"
# The killed worker held at most a window of frames (--window 4), each of which may be in another sweep.
((incomplete <= 4)) || fd_fail "more sweeps incomplete than the killed worker held frames"
# Every incomplete map says so with its frame count; the last sweeps are all complete.
grep -E '^sweep [0-9]+: ' "$FD_TMP/replay.out" | grep INCOMPLETE | grep -vqE '^sweep [0-9]+: ([0-9]+)/20 frames INCOMPLETE' \
  && fd_fail "an incomplete map without its frame count"
for n in $((SWEEPS - 2)) $((SWEEPS - 1)) $SWEEPS; do
  grep -qE "^sweep $n: 20/20 frames," "$FD_TMP/replay.out" || fd_fail "sweep $n not complete after the kill"
done
fd_alive fm0 || fd_fail "worker 0 died"
fd_stop depth_fit || fd_fail "depth_fit did not exit cleanly"
fd_stop fm0 || fd_fail "focus_measure 0 did not exit cleanly"
fd_log "PASS"
