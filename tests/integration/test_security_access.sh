#!/usr/bin/env bash
# DDS Security on the braking path (focus_measure → depth_fit → brake_monitor, a sweep at scene time 1.0 s = an
# obstacle at 2 m, vehicle at 3 m/s: BRAKE), every service with its own identity from focusdepth-pki services:
#  - an unauthenticated participant (FOCUSDEPTH_DDS_SECURITY=off) receives no DepthMap, BrakeDecision or
#    ServiceHealth, and its forged DepthMap (sweep 777, obstacle at 0.6 m) and VehicleState reach no decision;
#  - a participant with a certificate and permissions of another CA (its own consistent PKI, CN=depth_fit) gets
#    no BrakeDecision and its forged map reaches no decision either;
#  - a subscribe-only consumer issued by `focusdepth-pki issue` receives DepthMap and BrakeDecision;
#  - an authenticated identity without publish permission on DepthMap cannot even make the writer (exit 2, the
#    permissions file named), so brake_monitor never acts on its map.
# Control: the same forgery, everyone unsecured, does make brake_monitor decide on sweep 777 (the test can fail).
source "$(dirname "$0")/lib.sh"
fd_init "$@"
CLI=$FD_BUILD/tools/focusdepth/focusdepth
PROBE=$FD_BUILD/tools/dds_probe/dds_probe
PKI_TOOL=$FD_SOURCE/deploy/security/focusdepth-pki
PKI=$FOCUSDEPTH_DDS_SECURITY_DIR
CONFIG=$FD_TMP/deploy.yaml
# max_capture_age_s generous: under load a replayed sweep is older than the production 1 s, which would make the
# real map's BRAKE a FAULT; freshness is test_brake_fault_stale's, this test is about who may speak.
fd_local_deployment "$CONFIG" -e 's/^(  max_capture_age_s:) [0-9.]+/\1 10.0/'
grep -q '^  max_capture_age_s: 10.0' "$CONFIG" || fd_fail "deployment: max_capture_age_s not set"

"$PKI_TOOL" issue "$PKI" consumer --subscribe focusdepth/DepthMap,focusdepth/BrakeDecision 2>/dev/null ||
  fd_fail "issue consumer"
"$PKI_TOOL" init "$FD_TMP/rogue" 2>/dev/null && "$PKI_TOOL" issue "$FD_TMP/rogue" depth_fit \
  --publish DepthMap --subscribe BrakeDecision 2>/dev/null || fd_fail "rogue PKI"
"$CLI" render "$FD_SOURCE/deploy/scenes/approaching_obstacle.yaml" -o "$FD_TMP/sweep" --plan depth_of_field \
  --frames 30 --time 1.0 >/dev/null || fd_fail "render"

# run_pipeline TAG: the braking path, the probes beside it, one replayed sweep; logs as TAG_*.
run_pipeline() {
  local tag=$1
  fd_start "${tag}_fm0" "$FD_BUILD/services/focus_measure/focus_measure" --config "$CONFIG" --worker-id 0
  fd_start "${tag}_depth_fit" "$FD_BUILD/services/depth_fit/depth_fit" --config "$CONFIG"
  fd_start "${tag}_brake" "$FD_BUILD/services/brake_monitor/brake_monitor" --config "$CONFIG"
  fd_wait_line "$FD_TMP/${tag}_brake.err" "ready" 20 >/dev/null || fd_fail "$tag: brake_monitor did not start"
  fd_wait_line "$FD_TMP/${tag}_depth_fit.err" "ready" 20 >/dev/null || fd_fail "$tag: depth_fit did not start"
  fd_start "${tag}_intruder" env FOCUSDEPTH_DDS_SECURITY=off "$PROBE" --config "$CONFIG" --name intruder \
    --listen DepthMap,BrakeDecision,ServiceHealth --forge DepthMap,VehicleState --seconds 12
  if [[ $tag == secured ]]; then
    fd_start secured_rogue env FOCUSDEPTH_DDS_SECURITY_DIR="$FD_TMP/rogue" "$PROBE" --config "$CONFIG" \
      --name depth_fit --listen BrakeDecision --forge DepthMap --seconds 12
    # Longer than the forgers: on loaded cores the secured endpoints' key exchange can lag the map; brake_monitor
    # republishes its decision every heartbeat, so a consumer that matched late still hears one.
    fd_start secured_consumer "$PROBE" --config "$CONFIG" --name consumer --listen DepthMap,BrakeDecision \
      --seconds 30
  fi
  sleep 2  # the probes matched (or were refused) before the real map comes
  "$CLI" replay "$FD_TMP/sweep/sweep.yaml" --workers 1 --vehicle-speed 3 --require-complete \
    >"$FD_TMP/${tag}_replay.out" 2>"$FD_TMP/${tag}_replay.err" || fd_fail "$tag: replay: $(cat "$FD_TMP/${tag}_replay.err")"
  fd_wait_line "$FD_TMP/${tag}_brake.out" "^sweep 1 " 15 >/dev/null || fd_fail "$tag: no decision for sweep 1"
  local p
  for p in "${tag}_intruder" "${tag}_rogue" "${tag}_consumer"; do
    fd_pid "$p" >/dev/null || continue
    local pid; pid=$(fd_pid "$p")
    wait "$pid" || fd_fail "$p exited $?: $(cat "$FD_TMP/$p.err")"
  done
  for p in brake depth_fit fm0; do fd_stop "${tag}_$p" || fd_fail "$tag: $p did not exit cleanly"; done
}
count() { sed -nE "s/^$2 $3 ([0-9]+)$/\1/p" "$FD_TMP/$1.out"; }  # count LOG received|forged TOPIC

run_pipeline secured
cat "$FD_TMP/secured_brake.out" >&2
grep -Eq '^sweep 1 .*  BRAKE  ' "$FD_TMP/secured_brake.out" || fd_fail "secured: the real sweep did not BRAKE"
! grep -Eq '^sweep 777 ' "$FD_TMP/secured_brake.out" || fd_fail "secured: brake_monitor decided on a forged map"
[[ $(count secured_intruder forged DepthMap) -gt 50 ]] || fd_fail "intruder did not publish: $(cat "$FD_TMP/secured_intruder.out")"
for t in DepthMap BrakeDecision ServiceHealth; do
  [[ $(count secured_intruder received "$t") -eq 0 ]] || fd_fail "unauthenticated participant received $t"
done
[[ $(count secured_rogue received BrakeDecision) -eq 0 ]] || fd_fail "participant of another CA received BrakeDecision"
[[ $(count secured_consumer received DepthMap) -ge 1 ]] || fd_fail "consumer received no DepthMap"
[[ $(count secured_consumer received BrakeDecision) -ge 1 ]] || fd_fail "consumer received no BrakeDecision"
fd_log "secured: BRAKE on the real map; intruder received 0 DepthMap/BrakeDecision/ServiceHealth and its" \
  "$(count secured_intruder forged DepthMap) forged maps were ignored; another CA's participant received 0" \
  "decisions; consumer received $(count secured_consumer received DepthMap) maps, $(count secured_consumer received BrakeDecision) decisions"

# Authenticated, but the permissions of `record` grant no publish on DepthMap.
fd_expect_fail no_grant "refused by DDS Security: permissions $PKI/identities/record/permissions.p7s of identity 'record' do not grant publish on focusdepth/DepthMap" \
  "$PROBE" --config "$CONFIG" --name record --forge DepthMap --seconds 1

# Control: without security the same forgery is obeyed.
export FOCUSDEPTH_DDS_SECURITY=off
run_pipeline open 2>/dev/null
grep -Eq '^sweep 777 ' "$FD_TMP/open_brake.out" || fd_fail "control: unsecured, the forged map was not decided on"
fd_log "control (unsecured): brake_monitor decided on the forged map: $(grep -m1 -E '^sweep 777 ' "$FD_TMP/open_brake.out")"
fd_log "PASS"
