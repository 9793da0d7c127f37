#!/usr/bin/env bash
# dds: zero_copy under a burst: replay → ONE focus_measure worker with --window 24, so up to 24 frames are in flight
# to it at once, three times the local FocalFrame topic's keep-last history (topic::local::kFocalFrame). The writer
# must never overwrite a frame the worker has not taken: each one beyond the history goes on the sequence topic
# instead. Every frame must reach the worker (taken in place + over the sequence topic = sent), none may be lost,
# and every sweep must come back complete. A frame lost on the local path anyway must be counted by the worker
# (its local sequence has a gap) and show as an incomplete sweep: the accounting is checked whatever the outcome.
FD_SECURITY=off  # data sharing bypasses DDS Security
source "$(dirname "$0")/lib.sh"
fd_init "$@"
FM=$FD_BUILD/services/focus_measure/focus_measure
DF=$FD_BUILD/services/depth_fit/depth_fit
CLI=$FD_BUILD/tools/focusdepth/focusdepth
PLANES=30
SWEEPS=3
WINDOW=24
frames=$((PLANES * SWEEPS))

config=$FD_TMP/zero_copy.yaml
# depth_fit's sweep timeout far above a sweep's time through one busy worker: a map is incomplete only for a
# frame that never came, not for a slow machine.
fd_local_deployment "$config" -e 's/^(  zero_copy:) *false/\1 true/' -e 's/^(  sweep_timeout_s:) *[0-9.]+/\1 15.0/'
fd_sweep_section "$PLANES" >>"$config"
grep -q '^  zero_copy: true' "$config" || fd_fail "no zero_copy in the deployment copy"
grep -q '^  sweep_timeout_s: 15.0' "$config" || fd_fail "no sweep_timeout_s in the deployment copy"
"$CLI" render "$FD_SOURCE/deploy/scenes/three_objects.yaml" -o "$FD_TMP/sweep" --plan depth_of_field \
  --frames "$PLANES" >/dev/null || fd_fail "render failed"

fd_start fm "$FM" --config "$config" --worker-id 0
fd_start df "$DF" --config "$config"
fd_wait_line "$FD_TMP/fm.err" "ready" 30 >/dev/null || fd_fail "worker not ready"
fd_wait_line "$FD_TMP/df.err" "ready" 30 >/dev/null || fd_fail "depth_fit not ready"
# No --rate: the frames go as fast as the window lets them, a burst of WINDOW frames to the one worker.
fd_start replay "$CLI" replay "$FD_TMP/sweep/sweep.yaml" --config "$config" --workers 1 --window "$WINDOW" \
  --sweeps "$SWEEPS" --require-complete --discovery-timeout 40 --wait 20
replay_status=0
wait "$(fd_pid replay)" || replay_status=$?
cat "$FD_TMP/replay.out" >&2
fd_stop df || fd_fail "depth_fit did not exit cleanly"
fd_stop fm || fd_fail "worker did not exit cleanly"

summary=$(grep -E "^replay: depth maps " "$FD_TMP/replay.out") || fd_fail "replay printed no summary: $(cat "$FD_TMP/replay.err")"
lost_at_replay=$(sed -E 's/.*frames lost ([0-9]+).*/\1/' <<<"$summary")
line=$(grep -E "focus_measure 0: [0-9]+ frames zero-copy" "$FD_TMP/fm.err") || fd_fail "the worker took no frame in place"
fd_log "$line"
in_place=$(sed -E 's/.*: ([0-9]+) frames zero-copy.*/\1/' <<<"$line")
lost_local=$(sed -E 's/.*, ([0-9]+) lost before taken.*/\1/' <<<"$line")
[[ $lost_local =~ ^[0-9]+$ ]] || fd_fail "the worker does not say how many zero-copy frames it lost: $line"
received=$(grep -E "focus_measure 0: [0-9]+ frames received" "$FD_TMP/fm.err" | sed -E 's/.*: ([0-9]+) frames received.*/\1/')
fd_log "sent $frames, received $received ($in_place in place), lost on the local path $lost_local, lost per replay $lost_at_replay"
# The accounting holds whatever happened: what the worker did not receive it counted as lost, and the maps say so.
((received + lost_local == frames)) || fd_fail "frames uncounted: sent $frames, received $received, counted lost $lost_local"
if ((lost_local > 0)); then
  ((lost_at_replay >= lost_local)) || fd_fail "the worker lost $lost_local frames but the replay's maps miss only $lost_at_replay"
  incomplete=$(sed -E 's/.* complete, ([0-9]+) incomplete, ([0-9]+) missing.*/\1+\2/' <<<"$summary")
  (($incomplete > 0)) || fd_fail "frames lost but no sweep's map marked incomplete: $summary"
fi
# And nothing is lost at all: the sender never runs the local history over.
((lost_local == 0)) || fd_fail "$lost_local zero-copy frames overwritten before the worker took them"
((replay_status == 0)) || fd_fail "replay failed ($replay_status): $summary"
grep -q "depth maps $SWEEPS complete, 0 incomplete, 0 missing; frames lost 0" <<<"$summary" || fd_fail "$summary"
((in_place > 0)) || fd_fail "no frame went zero-copy"
fd_log "PASS"
