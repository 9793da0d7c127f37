#!/usr/bin/env bash
# The cross-host profile: UDP only, discovery through a discovery server (no multicast), here all on 127.0.0.1 in
# a loopback-only namespace. lens_control and lens_command find each other only through the server, on the
# profile's default address and on one given by FOCUSDEPTH_DISCOVERY_SERVER.
# Unsecured: Fast DDS 2.9.1's discovery server cannot serve secured clients (README "DDS Security": the server's
# GUID prefix becomes the certificate-derived one the clients do not expect; given that prefix, the secured server
# refuses the endpoints in EDP; with RTPS protection it aborts). The secured cross-host path is unicast peers
# (deploy/scripts/cross_host_worker.sh).
FD_SECURITY=off
source "$(dirname "$0")/lib.sh"
fd_init "$@"

SERVER=$(command -v fast-discovery-server || true)
[[ -n $SERVER ]] || fd_fail "fast-discovery-server not installed (fastdds-tools)"
EMULATOR=$FD_BUILD/tools/lens_emulator/lens_emulator
CONTROL=$FD_BUILD/services/lens_control/lens_control
COMMAND=$FD_BUILD/tools/lens_command/lens_command
CONFIG=$FD_SOURCE/deploy/config/local.yaml
export FOCUSDEPTH_DDS_PROFILE=$FD_SOURCE/deploy/dds/cross_host.xml

fd_start emulator "$EMULATOR"
device=$(fd_wait_line "$FD_TMP/emulator.out" '^/dev/' 5) || fd_fail "emulator printed no device"

for port in 11811 11812; do
  fd_log "discovery server on 127.0.0.1:$port"
  if [[ $port != 11811 ]]; then export FOCUSDEPTH_DISCOVERY_SERVER=127.0.0.1:$port; fi
  fd_start "server_$port" "$SERVER" -i 0 -l 127.0.0.1 -p "$port"
  fd_start "control_$port" "$CONTROL" --config "$CONFIG" --device "$device"
  fd_wait_line "$FD_TMP/control_$port.err" "lens_control: running" 10 >/dev/null || fd_fail "lens_control not running"
  out=$("$COMMAND" --config "$CONFIG" --power 16.5 --sweep 2 --plane 1 --timeout 15) ||
    fd_fail "no LENS_OK over the discovery server: $out"
  [[ $out == *"status=LENS_OK"* && $out == *"applied_dpt=16.5 "* ]] || fd_fail "unexpected answer: $out"
  fd_stop "control_$port" 10 || fd_fail "lens_control exit status $?"
  fd_stop "server_$port" 5 || true
done

fd_log "no discovery server: nothing is found (the profile really depends on it)"
export FOCUSDEPTH_DISCOVERY_SERVER=127.0.0.1:11899
fd_start control_alone "$CONTROL" --config "$CONFIG" --device "$device"
fd_wait_line "$FD_TMP/control_alone.err" "lens_control: running" 10 >/dev/null || fd_fail "lens_control not running"
set +e
out=$("$COMMAND" --config "$CONFIG" --power 16.5 --sweep 2 --plane 2 --timeout 3 2>&1)
rc=$?
set -e
[[ $rc -eq 3 ]] || fd_fail "found lens_control without a discovery server: rc=$rc $out"
fd_stop control_alone 10 || fd_fail "lens_control exit status $?"
echo "test_lens_cross_host: 1 passed, 0 failed"
