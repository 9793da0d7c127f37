#!/usr/bin/env bash
# A service whose DDS Security files cannot be used stops at start-up with exit 2 and one message naming the file:
# no identity, a missing key, a certificate from another CA, an expired certificate, a key not the certificate's,
# a tampered permissions document, governance signed by another CA, permissions granted to another subject (Fast
# DDS's own refusal), permissions without the service's DepthMap grant, and FOCUSDEPTH_DDS_SECURITY with a bad value. The same files, intact, start it.
source "$(dirname "$0")/lib.sh"
fd_init "$@"
PKI_TOOL=$FD_SOURCE/deploy/security/focusdepth-pki
DEPTH_FIT=$FD_BUILD/services/depth_fit/depth_fit
PKI=$FD_TMP/pki
unset FOCUSDEPTH_DDS_SECURITY_DIR  # the deployment's own block, pointing at $PKI, is under test here
"$PKI_TOOL" init "$PKI" 2>/dev/null
"$PKI_TOOL" issue "$PKI" depth_fit --publish DepthMap,ServiceHealth --subscribe SweepInfo,FocusMeasure 2>/dev/null
"$PKI_TOOL" init "$FD_TMP/other" 2>/dev/null
"$PKI_TOOL" issue "$FD_TMP/other" depth_fit --publish DepthMap 2>/dev/null
CONFIG=$FD_TMP/deploy.yaml
fd_local_deployment "$CONFIG" -e "s|^(    dir:) .*|\1 pki|"
grep -q "^    dir: pki" "$CONFIG" || fd_fail "no security dir in the deployment"
# identity IDENTITY: a deployment whose services join as IDENTITY
with_identity() { sed -E "s|^(    dir: pki)|\1\n    identity: $1|" "$CONFIG" >"$FD_TMP/deploy_$1.yaml"; echo "$FD_TMP/deploy_$1.yaml"; }
# variant NAME: a copy of depth_fit's identity as NAME, to break
variant() { cp -r "$PKI/identities/depth_fit" "$PKI/identities/$1"; echo "$PKI/identities/$1"; }
id=$PKI/identities

fd_expect_fail no_identity "DDS Security file $id/nobody: no identity 'nobody'" \
  "$DEPTH_FIT" --config "$(with_identity nobody)"

rm "$(variant no_key)/key.pem"
fd_expect_fail no_key "DDS Security file $id/no_key/key.pem: not found" "$DEPTH_FIT" --config "$(with_identity no_key)"

cp "$FD_TMP/other/identities/depth_fit/"{cert,key}.pem "$(variant foreign)/"
fd_expect_fail foreign_ca "DDS Security file $id/foreign/cert.pem: not issued by the identity CA $PKI/identity_ca.pem" \
  "$DEPTH_FIT" --config "$(with_identity foreign)"

v=$(variant expired)
openssl req -new -key "$v/key.pem" -subj /CN=depth_fit -out "$FD_TMP/req.pem" 2>/dev/null
openssl x509 -req -days -1 -in "$FD_TMP/req.pem" -CA "$PKI/identity_ca.pem" -CAkey "$PKI/private/identity_ca_key.pem" \
  -CAcreateserial -CAserial "$FD_TMP/serial" -out "$v/cert.pem" 2>/dev/null || fd_fail "openssl: expired certificate"
fd_expect_fail expired "DDS Security file $id/expired/cert.pem: certificate expired on " \
  "$DEPTH_FIT" --config "$(with_identity expired)"

cp "$FD_TMP/other/identities/depth_fit/key.pem" "$(variant wrong_key)/key.pem"
fd_expect_fail wrong_key "DDS Security file $id/wrong_key/key.pem: not the private key of $id/wrong_key/cert.pem" \
  "$DEPTH_FIT" --config "$(with_identity wrong_key)"

v=$(variant tampered)
sed -i 's|<topic>focusdepth/SweepInfo</topic>|<topic>focusdepth/BrakeDecision</topic>|' "$v/permissions.p7s"
grep -q "focusdepth/BrakeDecision" "$v/permissions.p7s" || fd_fail "permissions not tampered"
fd_expect_fail tampered "DDS Security file $id/tampered/permissions.p7s: signature does not verify against the permissions CA" \
  "$DEPTH_FIT" --config "$(with_identity tampered)"

cp "$PKI/governance.p7s" "$FD_TMP/governance.p7s"
cp "$FD_TMP/other/governance.p7s" "$PKI/governance.p7s"
fd_expect_fail foreign_governance "DDS Security file $PKI/governance.p7s: signature does not verify" \
  "$DEPTH_FIT" --config "$CONFIG"
cp "$FD_TMP/governance.p7s" "$PKI/governance.p7s"

# Valid files, but the permissions are brake_monitor's (subject CN=brake_monitor): Fast DDS refuses the participant.
"$PKI_TOOL" issue "$PKI" brake_monitor --subscribe DepthMap 2>/dev/null
cp "$PKI/identities/brake_monitor/permissions.p7s" "$(variant swapped)/permissions.p7s"
fd_expect_fail swapped "DDS participant 'depth_fit': DDS Security refused identity 'swapped'" \
  "$DEPTH_FIT" --config "$(with_identity swapped)"

# Valid, but depth_maps may only subscribe to DepthMap: depth_fit's DepthMap writer is refused, the file named.
"$PKI_TOOL" issue "$PKI" depth_maps --subscribe DepthMap 2>/dev/null
fd_expect_fail no_grant "DDS writer on focusdepth/DepthMap: refused by DDS Security: permissions $id/depth_maps/permissions.p7s of identity 'depth_maps' do not grant publish on focusdepth/DepthMap" \
  "$DEPTH_FIT" --config "$(with_identity depth_maps)"

FOCUSDEPTH_DDS_SECURITY=maybe fd_expect_fail bad_switch "environment FOCUSDEPTH_DDS_SECURITY: 'maybe' is not on\|off" \
  "$DEPTH_FIT" --config "$CONFIG"

# The intact identity starts (and stops cleanly).
fd_start depth_fit "$DEPTH_FIT" --config "$CONFIG"
fd_wait_line "$FD_TMP/depth_fit.err" "ready" 20 >/dev/null || fd_fail "depth_fit with intact files did not start"
fd_stop depth_fit || fd_fail "depth_fit did not exit cleanly"
fd_log "PASS"
