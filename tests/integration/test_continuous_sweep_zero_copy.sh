#!/usr/bin/env bash
# test_continuous_sweep.sh (stepped, continuous and both-ramp sweeps through production acquisition) with dds:
# zero_copy on: acquisition sends its workers their frames over data sharing. A continuous sweep publishes a whole
# ramp at once, more frames to a worker than the local history holds (57 of 60 frames arrived, silently, before
# the sender bounded its untaken frames), and a worker's first WorkerStatus makes acquisition open its local writer
# while another worker's echo comes in (that deadlocked acquisition in the stepped phase). The inner test's
# complete maps need every frame; here every acquisition must have sent frames in place, and no worker may have
# lost one on the local path.
FD_SECURITY=off  # data sharing bypasses DDS Security
source "$(dirname "$0")/lib.sh"
fd_init "$@"
TMPDIR=$FD_TMP FD_KEEP_TMP=1 FOCUSDEPTH_DDS_ZERO_COPY=on \
  bash "$FD_SOURCE/tests/integration/test_continuous_sweep.sh" "$FD_BUILD" "$FD_SOURCE" \
  || fd_fail "test_continuous_sweep.sh failed with zero_copy on"
inner=$(ls -d "$FD_TMP"/fd_test_continuous_sweep.*) || fd_fail "no logs of the inner test"
runs=0
for acq in "$inner"/acq_*.err; do
  run=$(basename "$acq" .err)
  run=${run#acq_}
  line=$(grep -E "acquisition: [0-9]+ frames zero-copy" "$acq") || fd_fail "$run: acquisition sent no frame zero-copy"
  fd_log "$run: ${line#*INFO }"
  [[ $line =~ acquisition:\ ([0-9]+)\ frames\ zero-copy.*,\ 0\ loans\ or\ writes\ refused ]] \
    || fd_fail "$run: loans or writes refused: $line"
  ((BASH_REMATCH[1] > 0)) || fd_fail "$run: no frame went zero-copy"
  for fm in "$inner"/fm?_"$run".err; do
    w=$(grep -E "focus_measure [0-9]+: [0-9]+ frames zero-copy" "$fm") || continue  # a worker that got none
    [[ $w == *" 0 of them overwritten in use, 0 lost before taken" ]] || fd_fail "$run: ${w#*INFO }"
  done
  runs=$((runs + 1))
done
((runs >= 4)) || fd_fail "expected the stepped, continuous, both and nolag runs, found $runs"
fd_log "PASS"
