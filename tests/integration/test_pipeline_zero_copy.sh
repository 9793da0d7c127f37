#!/usr/bin/env bash
# dds: zero_copy end to end: replay → 2 focus_measure workers over their local FocalFrame topics (Fast DDS data
# sharing with loans) → depth_fit. The same replayed sweeps first over the sequence topic (zero_copy off), then with
# zero_copy on and worker 1 started only after replay made its writers (a late-joining data-sharing reader, which
# the sender must address only once it echoed the probe). Every sweep must come back complete with 0 frames lost,
# every frame must have gone zero-copy, the depth maps must equal the copy path's, and the data-sharing pools in
# /dev/shm must be gone after a clean exit. Then zero_copy with DDS Security on: refused (exit 2, one message).
FD_SECURITY=off  # data sharing bypasses DDS Security: the two exclude each other (checked at the end)
source "$(dirname "$0")/lib.sh"
fd_init "$@"
FM=$FD_BUILD/services/focus_measure/focus_measure
DF=$FD_BUILD/services/depth_fit/depth_fit
CLI=$FD_BUILD/tools/focusdepth/focusdepth
PLANES=30
SWEEPS=3

fd_local_deployment "$FD_TMP/copy.yaml"
fd_sweep_section "$PLANES" >>"$FD_TMP/copy.yaml"
fd_local_deployment "$FD_TMP/zero_copy.yaml" -e 's/^(  zero_copy:) *false/\1 true/'
fd_sweep_section "$PLANES" >>"$FD_TMP/zero_copy.yaml"
grep -q '^  zero_copy: true' "$FD_TMP/zero_copy.yaml" || fd_fail "no zero_copy in the deployment copy"
"$CLI" render "$FD_SOURCE/deploy/scenes/three_objects.yaml" -o "$FD_TMP/sweep" --plan depth_of_field \
  --frames "$PLANES" >/dev/null || fd_fail "render failed"

# pools_of PID...: the data-sharing segments in /dev/shm of those processes (the GUID prefix carries the pid's low
# 16 bits, little endian, in bytes 4-5: pipeline_lib.sh fd_kill9).
pools_of() {
  local pid
  for pid in "$@"; do
    ls /dev/shm/ 2>/dev/null | grep -E "^fast_datasharing_01\.0f\.[0-9a-f]{2}\.[0-9a-f]{2}\.$(printf '%02x' $((pid & 0xff)))\.$(printf '%02x' $(((pid >> 8) & 0xff)))\." || true
  done
}

# run MODE: the pipeline with deployment MODE.yaml; maps into $FD_TMP/maps_MODE. zero_copy starts worker 1 late.
run() {
  local mode=$1 config="$FD_TMP/$1.yaml"
  mkdir -p "$FD_TMP/maps_$mode"
  fd_start "fm0_$mode" "$FM" --config "$config" --worker-id 0
  fd_start "df_$mode" "$DF" --config "$config"
  fd_wait_line "$FD_TMP/fm0_$mode.err" "ready" 30 >/dev/null || fd_fail "$mode: worker 0 not ready"
  fd_wait_line "$FD_TMP/df_$mode.err" "ready" 30 >/dev/null || fd_fail "$mode: depth_fit not ready"
  if [[ $mode == copy ]]; then
    fd_start "fm1_$mode" "$FM" --config "$config" --worker-id 1
    fd_wait_line "$FD_TMP/fm1_$mode.err" "ready" 30 >/dev/null || fd_fail "$mode: worker 1 not ready"
  fi
  fd_start "replay_$mode" "$CLI" replay "$FD_TMP/sweep/sweep.yaml" --config "$config" --workers 2 \
    --sweeps "$SWEEPS" --save-depth "$FD_TMP/maps_$mode" --require-complete --discovery-timeout 40 --wait 20
  if [[ $mode == zero_copy ]]; then
    # replay made both workers' local writers at start; worker 1's reader joins them 2 s later.
    sleep 2
    fd_alive "replay_$mode" || fd_fail "$mode: replay ended before the late worker: $(cat "$FD_TMP/replay_$mode.err")"
    fd_start "fm1_$mode" "$FM" --config "$config" --worker-id 1
  fi
  local replay_pid
  replay_pid=$(fd_pid "replay_$mode")
  wait "$replay_pid" || { cat "$FD_TMP/replay_$mode.out" "$FD_TMP/replay_$mode.err" >&2; fd_fail "$mode: replay failed"; }
  cat "$FD_TMP/replay_$mode.out" >&2
  grep -q "depth maps $SWEEPS complete, 0 incomplete, 0 missing; frames lost 0" "$FD_TMP/replay_$mode.out" \
    || fd_fail "$mode: maps incomplete or frames lost"
  local pids=("$(fd_pid "fm0_$mode")" "$(fd_pid "fm1_$mode")" "$(fd_pid "df_$mode")" "$replay_pid")
  [[ $mode == zero_copy ]] && pools_during=$(pools_of "${pids[@]}")
  fd_stop "df_$mode" || fd_fail "$mode: depth_fit did not exit cleanly"
  fd_stop "fm0_$mode" || fd_fail "$mode: worker 0 did not exit cleanly"
  fd_stop "fm1_$mode" || fd_fail "$mode: worker 1 did not exit cleanly"
  local left
  left=$(pools_of "${pids[@]}")
  [[ -z $left ]] || fd_fail "$mode: data-sharing pools left in /dev/shm after a clean exit: $left"
}

run copy
grep -q "zero-copy" "$FD_TMP/replay_copy.out" "$FD_TMP"/fm?_copy.err && fd_fail "copy: zero-copy used with zero_copy off"
run zero_copy
frames=$((PLANES * SWEEPS))
grep -q "replay: $frames frames zero-copy (data sharing), 0 loans or writes refused" "$FD_TMP/replay_zero_copy.out" \
  || fd_fail "zero_copy: not all $frames frames went zero-copy"
[[ -n $pools_during ]] || fd_fail "zero_copy: no data-sharing pool in /dev/shm while running"
fd_log "pools while running: $(wc -w <<<"$pools_during"), none left after"
taken=0
for k in 0 1; do
  line=$(grep -E "focus_measure $k: [0-9]+ frames zero-copy" "$FD_TMP/fm${k}_zero_copy.err") \
    || fd_fail "zero_copy: worker $k took no frame in place"
  fd_log "$line"
  [[ $line == *" 0 of them overwritten in use, 0 lost before taken" ]] || fd_fail "zero_copy: worker $k: frames overwritten or lost: $line"
  n=$(sed -E 's/.*: ([0-9]+) frames zero-copy.*/\1/' <<<"$line")
  ((n > 0)) || fd_fail "zero_copy: the late worker $k got no frame in place"
  taken=$((taken + n))
done
((taken == frames)) || fd_fail "zero_copy: workers took $taken frames in place, replay sent $frames"

/usr/bin/python3 - "$FD_TMP/maps_copy" "$FD_TMP/maps_zero_copy" "$SWEEPS" <<'PY' || fd_fail "zero-copy maps differ"
import sys, cv2, numpy as np
copy_dir, zc_dir, sweeps = sys.argv[1], sys.argv[2], int(sys.argv[3])
for s in range(1, sweeps + 1):
    a = cv2.imread(f"{copy_dir}/depth_{s}.tiff", cv2.IMREAD_UNCHANGED)
    b = cv2.imread(f"{zc_dir}/depth_{s}.tiff", cv2.IMREAD_UNCHANGED)
    assert a is not None and b is not None, f"sweep {s}: a map is missing"
    same = (a == b) | (np.isnan(a) & np.isnan(b)) | (np.isinf(a) & np.isinf(b) & (np.sign(a) == np.sign(b)))
    finite = np.isfinite(a).sum()
    print(f"sweep {s}: {a.shape[1]}x{a.shape[0]}, {finite} cells with depth, zero-copy = copy in "
          f"{same.mean():.6f} of cells", file=sys.stderr)
    if not same.all() or finite < 0.1 * a.size:
        sys.exit(1)
PY

# With DDS Security on, zero_copy is refused before anything starts.
FOCUSDEPTH_DDS_SECURITY_DIR=$(fd_security_pki) FOCUSDEPTH_DDS_SECURITY=on fd_expect_fail security_zero_copy \
  "zero_copy cannot be combined with DDS Security" "$FM" --config "$FD_TMP/zero_copy.yaml" --worker-id 0
fd_log "PASS"
