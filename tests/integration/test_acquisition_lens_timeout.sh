#!/usr/bin/env bash
# No lens answers (lens_control is not running): acquisition commands the first plane, times out, commands it
# again, then aborts the sweep and reports it — on stdout, in its summary and exit status (1), and as errors in its
# ServiceHealth; no frame goes out for an unset lens. Then a lens that fails a command (out of range)
# aborts the sweep at once with the lens's message. First of all: no camera at all is a start-up device fault (exit 3).
source "$(dirname "$0")/lib.sh"
fd_init "$@"
source "$FD_LIB_DIR/acquisition_setup.sh"

acq_deployment 4
sed -i 's/^  sweeps: 3$/  sweeps: 2/; s/^  lens_timeout_ms: 400$/  lens_timeout_ms: 150/' "$FD_TMP/deploy.yaml"
acq_run 30
[[ $acq_status -eq 3 ]] || fd_fail "acquisition without a camera exited $acq_status, not 3 (device fault)"
grep -q ' ERROR acquisition: camera 127.0.0.1: ' "$FD_TMP/acquisition.err" || fd_fail "the missing camera is not named"

acq_start_camera
acq_start_sink sink1 1 --health acquisition
acq_run 60
[[ $acq_status -eq 1 ]] || fd_fail "acquisition exited $acq_status, not 1"
[[ $(grep -Ec '^sweep [0-9]+: 0/4 frames in .*ABORTED: sweep [0-9]+ plane 1: no settled LensState within 150 ms after 2 command\(s\)$' \
  "$FD_TMP/acquisition.out") -eq 2 ]] || fd_fail "aborted sweeps not reported"
grep -q 'no lens_control discovered within 10 s' "$FD_TMP/acquisition.err" || fd_fail "missing lens not said"
grep -q 'plane 1: no settled LensState within 150 ms; commanding again' "$FD_TMP/acquisition.err" || fd_fail "no retry"
grep -q ' 0 sweeps complete, 2 aborted; 0 frames published' "$FD_TMP/acquisition.err" || fd_fail "summary"
grep -q 'lens timeouts 4, errors 0' "$FD_TMP/acquisition.err" || fd_fail "lens timeouts not counted"
grep -q '^frame ' "$FD_TMP/sink1.out" && fd_fail "frames were sent without a lens"
# The last heartbeat (HEALTH_STOPPING) counts every error said: 2 retries + 2 aborts + the missing lens.
fd_wait_line "$FD_TMP/sink1.out" '^health service=acquisition state=4 .* errors=5 last_error=.*sweep aborted' 5 \
  >/dev/null || fd_fail "ServiceHealth does not count the errors: $(grep health "$FD_TMP/sink1.out" | tail -n 2)"

# A lens whose range excludes the plan: lens_control answers LENS_OUT_OF_RANGE; the sweep aborts at once.
fd_start lens_emulator "$FD_BUILD/tools/lens_emulator/lens_emulator" --settle-ms 1 --min-dpt 8.3 --max-dpt 18.0
pty=$(fd_wait_line "$FD_TMP/lens_emulator.out" '^/dev/' 10) || fd_fail "lens_emulator gave no device"
fd_start lens_control "$FD_BUILD/services/lens_control/lens_control" --config "$FD_TMP/deploy.yaml" --device "$pty"
fd_wait_line "$FD_TMP/lens_control.err" 'lens_control: lens ' 15 >/dev/null || fd_fail "lens_control did not connect"
sed -i 's/^  sweeps: 2$/  sweeps: 1/' "$FD_TMP/deploy.yaml"
acq_run 60
[[ $acq_status -eq 1 ]] || fd_fail "acquisition exited $acq_status with a failing lens"
grep -Eq '^sweep [0-9]+: 0/4 frames in .*ABORTED: sweep [0-9]+ plane 1: lens error: .+' "$FD_TMP/acquisition.out" ||
  fd_fail "lens error not reported"
grep -q 'lens timeouts 0, errors 1' "$FD_TMP/acquisition.err" || fd_fail "lens error not counted"
fd_log "PASS"
