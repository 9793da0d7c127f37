#!/usr/bin/env bash
# Shared set-up of the test_acquisition_*.sh scripts (sourced after lib.sh's fd_init): a deployment file in $FD_TMP
# and helpers that start the simulated lens (lens_emulator + lens_control), fake_camera and stand-in workers.

# acq_deployment PLANES [KEY: VALUE ...]: writes $FD_TMP/deploy.yaml — the three-object scene, a depth-of-field sweep
# sub-sampled to PLANES planes, the local shared-memory DDS profile — with each KEY: VALUE in its acquisition: section,
# in place of the default line for that key (sweeps: 3, …) or added. (A key written twice is a config error.)
acq_deployment() {
  local planes=$1; shift
  local -a acq=("sweeps: 3" "lens_timeout_ms: 400" "worker_timeout_ms: 1000" "worker_status_period_ms: 100"
    "health_period_s: 0.5")
  local extra i found
  for extra in "$@"; do
    found=0
    for i in "${!acq[@]}"; do
      [[ ${acq[$i]%%:*} == "${extra%%:*}" ]] && { acq[$i]=$extra; found=1; }
    done
    ((found)) || acq+=("$extra")
  done
  cat >"$FD_TMP/deploy.yaml" <<YAML
dds:
  profile_file: $FD_SOURCE/deploy/dds/local.xml
  domain_id: 0
lens_control:
  device: /dev/null
  settle_time_s: 0.002
  health_period_s: 0.5
camera:
  device: 127.0.0.1
  width: 640
  height: 480
  timeout_ms: 500
sweep:
  plan: depth_of_field
  near_m: 0.5
  far_m: 10.0
  subsample: $planes
acquisition:
$(for line in "${acq[@]}"; do echo "  $line"; done)
scene:
  file: $FD_SOURCE/deploy/scenes/three_objects.yaml
  fixed_seed: 5
YAML
}

# acq_start_lens: lens_emulator on a pty, lens_control on it.
acq_start_lens() {
  fd_start lens_emulator "$FD_BUILD/tools/lens_emulator/lens_emulator" --settle-ms 1
  local pty
  pty=$(fd_wait_line "$FD_TMP/lens_emulator.out" '^/dev/' 10) || fd_fail "lens_emulator gave no device"
  fd_start lens_control "$FD_BUILD/services/lens_control/lens_control" --config "$FD_TMP/deploy.yaml" --device "$pty"
  fd_wait_line "$FD_TMP/lens_control.err" 'lens_control: lens ' 15 >/dev/null || fd_fail "lens_control did not connect"
}

# acq_start_lens_link: lens_emulator behind the symlink $FD_TMP/ttyLens (LINK; SIGUSR2 to the emulator unplugs and
# plugs it back), lens_control on it.
acq_start_lens_link() {
  LINK=$FD_TMP/ttyLens
  fd_start lens_emulator "$FD_BUILD/tools/lens_emulator/lens_emulator" --settle-ms 1 --link "$LINK"
  fd_wait_line "$FD_TMP/lens_emulator.out" "^$LINK\$" 10 >/dev/null || fd_fail "lens_emulator gave no device"
  fd_start lens_control "$FD_BUILD/services/lens_control/lens_control" --config "$FD_TMP/deploy.yaml" --device "$LINK"
  fd_wait_line "$FD_TMP/lens_control.err" 'lens_control: lens ' 15 >/dev/null || fd_fail "lens_control did not connect"
}

# acq_start_camera: fake_camera following the lens over DDS.
acq_start_camera() {
  fd_start fake_camera "$FD_BUILD/tools/fake_camera/fake_camera" --config "$FD_TMP/deploy.yaml"
  fd_wait_line "$FD_TMP/fake_camera.out" '^ready 127\.0\.0\.1 640x480' 30 >/dev/null || fd_fail "fake_camera not ready"
}

# acq_start_sink NAME WORKER_ID [ARGS...]: a stand-in focus worker saving frames into $FD_TMP/NAME/.
acq_start_sink() {
  local name=$1 id=$2; shift 2
  mkdir -p "$FD_TMP/$name"
  fd_start "$name" "$FD_BUILD/tools/fake_camera/frame_sink" --config "$FD_TMP/deploy.yaml" --worker-id "$id" \
    --status-period-ms 100 --save-dir "$FD_TMP/$name" "$@"
  fd_wait_line "$FD_TMP/$name.err" "worker $id ready" 15 >/dev/null || fd_fail "$name not ready"
}

# acq_run TIMEOUT_S [ARGS...]: runs acquisition to its end; its status in $acq_status.
acq_run() {
  local t=$1; shift
  acq_status=0
  timeout "$t" "$FD_BUILD/services/acquisition/acquisition" --config "$FD_TMP/deploy.yaml" "$@" \
    >"$FD_TMP/acquisition.out" 2>"$FD_TMP/acquisition.err" || acq_status=$?
  fd_log "acquisition exited $acq_status"
  cat "$FD_TMP/acquisition.out" >&2
  tail -n 5 "$FD_TMP/acquisition.err" >&2
}

# acq_start_arv_fake NAME: Aravis' own GigE Vision fake camera (arv-fake-gv-camera-0.8, serial ARV01) on 127.0.0.1,
# waited for with camera_probe (the tool prints nothing when it is ready).
acq_start_arv_fake() {
  local name=$1 probe=$FD_BUILD/tools/fake_camera/camera_probe
  command -v arv-fake-gv-camera-0.8 >/dev/null || fd_fail "arv-fake-gv-camera-0.8 (aravis-tools) missing"
  fd_start "$name" arv-fake-gv-camera-0.8 -i 127.0.0.1 -s ARV01
  for _ in $(seq 100); do
    if "$probe" --device 127.0.0.1 --trigger software --frames 1 --timeout-ms 3000 >"$FD_TMP/$name.probe" 2>&1 &&
      grep -q 'serial=ARV01' "$FD_TMP/$name.probe"; then
      return 0
    fi
    sleep 0.2
  done
  fd_fail "Aravis' fake camera did not answer: $(cat "$FD_TMP/$name.probe")"
}

# acq_health_counter FILE NAME: NAME's value in the last health_counters line of FILE (frame_sink --health), or -1.
acq_health_counter() {
  local line
  line=$(grep '^health_counters ' "$1" | tail -n 1) || { echo -1; return; }
  [[ $line =~ \ $2=([0-9]+) ]] && echo "${BASH_REMATCH[1]}" || echo -1
}

# acq_camera_vanish CAMERA LOST_REGEX SWEEP_REGEX [FILE REGEX]: kills the fake camera started as CAMERA
# (acq_start_arv_fake), starts it again 2 s after acquisition reported LOST_REGEX (and FILE had a line matching
# REGEX, if given), and fails unless no whole sweep (SWEEP_REGEX, a Python regex on acquisition.out) completed while
# it was away and one did after the reopen (camera_vanish_watch.py). Sets TIMES to the watcher's timing line.
acq_camera_vanish() {
  local camera=$1 lost=$2 sweep=$3; shift 3
  fd_start watcher /usr/bin/python3 "$FD_LIB_DIR/camera_vanish_watch.py" "$(fd_pid "$camera")" "$FD_TMP" "$lost" \
    "$sweep" "$@"
  fd_wait_line "$FD_TMP/watcher.out" '^restart$' 60 >/dev/null ||
    fd_fail "the loss was not reported: $(cat "$FD_TMP/watcher.out" "$FD_TMP/watcher.err")"
  fd_start "${camera}_again" arv-fake-gv-camera-0.8 -i 127.0.0.1 -s ARV01  # no probe: it would compete with the reopen
  touch "$FD_TMP/restarted"
  local status=0
  wait "$(fd_pid watcher)" || status=$?
  ((status == 0)) || fd_fail "watcher: $(cat "$FD_TMP/watcher.out" "$FD_TMP/watcher.err")"
  TIMES=$(grep '^lost_ms=' "$FD_TMP/watcher.out")
  fd_log "$TIMES"
  [[ $TIMES == *" whole_sweeps_while_away=0 "* ]] || fd_fail "a sweep completed while the camera was away"
}

# acq_stop_continuous TIMEOUT_S: stops acquisition (exit 0, or 1 for an error it counted) and sets SUMMARY to its
# continuous-mode summary line; fails if a sweep went out with frames missing.
acq_stop_continuous() {
  local status=0
  fd_stop acquisition "$1" || status=$?
  [[ $status -eq 0 || $status -eq 1 ]] || fd_fail "acquisition exited $status"
  SUMMARY=$(grep 'acquisition: continuous: [0-9]* sweeps' "$FD_TMP/acquisition.err") || fd_fail "no summary"
  fd_log "$SUMMARY"
  if grep -E '^sweep [0-9]+: ([0-9]+)/([0-9]+) frames' "$FD_TMP/acquisition.out" |
    grep -vE '^sweep [0-9]+: ([0-9]+)/\1 frames'; then
    fd_fail "a sweep went out with frames missing"
  fi
}
