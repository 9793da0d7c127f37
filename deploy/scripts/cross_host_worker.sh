#!/usr/bin/env bash
# cross_host_worker.sh BUILD_DIR [SWEEPS]: one focus worker on "another ECU" — a second network namespace joined to
# this one by a veth pair — processing frames that cross the link over UDP (deploy/dds/cross_host.xml, discovery
# through fast-discovery-server). Host side: the discovery server, depth_fit and the frame source (`focusdepth
# replay` of a rendered sweep). Prints how many frames the far worker processed, and the replay's figures as a
# RESULT line (frames/s, lost, latency; see tests/bench/pipeline/run_throughput.sh). Everything happens in namespaces
# this script makes: the outer one has only loopback and the veth; addresses are from 198.18.0.0/15 (RFC 2544,
# benchmarking), which exist only inside them. Needs root (ip netns).
# DDS Security: on by default. Fast DDS 2.9.1's discovery server cannot serve secured participants (README "DDS
# Security"), so the default (CROSS_HOST_DISCOVERY=peers) discovers by unicast to the two addresses instead
# (SIMPLE discovery, initial peers, UDP only), every process secured: the host side with the PKI of out/security,
# the far ECU holding only the CA certificates, the governance and its worker's identity (focus_measure_0) in a
# folder of its own. FOCUSDEPTH_DDS_SECURITY=off runs the same unsecured (to compare). CROSS_HOST_DISCOVERY=server
# uses fast-discovery-server and deploy/dds/cross_host.xml, always unsecured.
set -euo pipefail
[[ $# -ge 1 ]] || { echo "usage: $0 BUILD_DIR [SWEEPS]" >&2; exit 2; }
[[ $(id -u) -eq 0 ]] || { echo "$0: needs root (network namespaces with a veth pair)" >&2; exit 2; }
if [[ "${FOCUSDEPTH_IN_NETNS:-}" != 1 ]]; then
  exec unshare -n -- env FOCUSDEPTH_IN_NETNS=1 bash -c 'ip link set lo up && exec "$@"' bash "$0" "$@"
fi
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
BUILD=$(cd "$1" && pwd)
SWEEPS=${2:-5}
HOST_IP=198.18.0.1
ECU_IP=198.18.0.2
NS=fd_ecu_$$
TMP=$(mktemp -d "${TMPDIR:-/tmp}/fd_cross_host.XXXXXX")
PIDS=()
cleanup() {
  local p
  for p in "${PIDS[@]}"; do kill -TERM "$p" 2>/dev/null || true; done
  for p in "${PIDS[@]}"; do wait "$p" 2>/dev/null || true; done
  ip netns del "$NS" 2>/dev/null || true
  [[ -n ${FD_KEEP_TMP:-} ]] && echo "logs kept in $TMP" || rm -rf "$TMP"
}
trap cleanup EXIT

# The second ECU: its own namespace, the far end of the veth.
ip netns add "$NS"
ip link add fd_host type veth peer name fd_ecu
ip link set fd_ecu netns "$NS"
ip addr add "$HOST_IP/30" dev fd_host
ip link set fd_host up
ip netns exec "$NS" ip addr add "$ECU_IP/30" dev fd_ecu
ip netns exec "$NS" ip link set fd_ecu up
ip netns exec "$NS" ip link set lo up
ip netns exec "$NS" ip -brief addr show fd_ecu | grep -q "$ECU_IP" || { echo "$0: veth not set up" >&2; exit 1; }

export FOCUSDEPTH_DDS_DOMAIN=$((100 + RANDOM % 120))
CONFIG=$ROOT/deploy/config/local.yaml
ECU_ENV=()
DISCOVERY=${CROSS_HOST_DISCOVERY:-peers}
if [[ $DISCOVERY == server ]]; then
  export FOCUSDEPTH_DDS_PROFILE=$ROOT/deploy/dds/cross_host.xml
  export FOCUSDEPTH_DISCOVERY_SERVER=$HOST_IP:11811
  export FOCUSDEPTH_DDS_SECURITY=off
  /usr/bin/fast-discovery-server -i 0 -l "$HOST_IP" -p 11811 >"$TMP/discovery.out" 2>&1 &
  PIDS+=("$!")
else
  # cross_host.xml's transport, discovery by unicast to both ECUs instead of through a server.
  sed -E -e '/<discoveryProtocol>/d' -e '/<discoveryServersList>/,/<\/discoveryServersList>/d' \
      -e "s|</discovery_config>|</discovery_config><initialPeersList><locator><udpv4><address>$HOST_IP</address></udpv4></locator><locator><udpv4><address>$ECU_IP</address></udpv4></locator></initialPeersList>|" \
      -e 's|focusdepth_cross_host"|focusdepth_cross_host_peers"|' \
      "$ROOT/deploy/dds/cross_host.xml" >"$TMP/cross_host_peers.xml"
  grep -q "<address>$ECU_IP</address>" "$TMP/cross_host_peers.xml" || { echo "$0: peers profile not made" >&2; exit 1; }
  export FOCUSDEPTH_DDS_PROFILE=$TMP/cross_host_peers.xml
  "$ROOT/deploy/security/focusdepth-pki" services "$ROOT/out/security" 2>"$TMP/pki.err" ||
    { echo "$0: focusdepth-pki services failed: $(cat "$TMP/pki.err")" >&2; exit 1; }
  ecu=$TMP/ecu_security
  mkdir -p "$ecu/identities"
  cp "$ROOT/out/security/"{identity_ca.pem,permissions_ca.pem,governance.p7s} "$ecu/"
  cp -r "$ROOT/out/security/identities/focus_measure_0" "$ecu/identities/"
  ECU_ENV=(env FOCUSDEPTH_DDS_SECURITY_DIR="$ecu")
  # depth_fit takes the PKI from local.yaml; replay has no deployment and needs the folder given. An unsecured
  # replay is simply ignored by the secured worker (no authentication, nothing matched, nothing said).
  export FOCUSDEPTH_DDS_SECURITY_DIR=$ROOT/out/security
fi
"$BUILD/tools/focusdepth/focusdepth" render "$ROOT/deploy/scenes/three_objects.yaml" -o "$TMP/sweep" \
  --plan depth_of_field --frames 20 >/dev/null

"$BUILD/services/depth_fit/depth_fit" --config "$CONFIG" >"$TMP/depth_fit.out" 2>"$TMP/depth_fit.err" &
PIDS+=("$!")
ip netns exec "$NS" "${ECU_ENV[@]}" "$BUILD/services/focus_measure/focus_measure" --config "$CONFIG" --worker-id 0 \
  >"$TMP/worker.out" 2>"$TMP/worker.err" &
WORKER=$!
PIDS+=("$WORKER")
echo "cross-host: worker 0 in namespace $NS ($ECU_IP), depth_fit and replay here ($HOST_IP), UDP over the veth," \
     "discovery $DISCOVERY, security ${FOCUSDEPTH_DDS_SECURITY:-on}"
status=0
"$BUILD/tools/focusdepth/focusdepth" replay "$TMP/sweep/sweep.yaml" --workers 1 --sweeps "$SWEEPS" \
  --discovery-timeout 30 --wait 10 >"$TMP/replay.out" || status=$?
grep -v '^replay: result ' "$TMP/replay.out" | sed 's/^/cross-host: /'
# The same figures as the pipeline benchmark's RESULT lines (tests/bench/pipeline/result_line.sh reads them).
sed -nE "s/^replay: result workers=[0-9]+ rate=[^ ]+ (.*)/RESULT method=auto workers=1 rate=full \1 host=cross_host discovery=$DISCOVERY security=${FOCUSDEPTH_DDS_SECURITY:-on}/p" \
  "$TMP/replay.out"
kill -TERM "$WORKER"
wait "$WORKER" || true
processed=$(sed -nE 's/^focus_measure 0: ([0-9]+) frames received, ([0-9]+) processed.*/\2/p' "$TMP/worker.err")
echo "cross-host: the worker across the veth processed ${processed:-0} frames"
[[ $status -eq 0 && ${processed:-0} -gt 0 ]] || { echo "cross-host: FAILED" >&2; tail -n 5 "$TMP"/*.err >&2; exit 1; }
