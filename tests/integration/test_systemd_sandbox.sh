#!/usr/bin/env bash
# The units' confinement does not break the pipeline: focus_measure, depth_fit and brake_monitor, fed by
# `focusdepth replay`, each under sandbox_run.sh (a read-only /, a private /tmp, no /home, user nobody without
# groups or capabilities, umask 077: ProtectSystem=strict, PrivateTmp, ProtectHome, User=, NoNewPrivileges,
# UMask= approximated without systemd) publish BrakeDecisions over Fast DDS shared memory as unconfined ones do;
# what Fast DDS made in /dev/shm for them is the user's, writable by it alone; each exits 0 on SIGTERM, and none
# was refused a file. Secured (DDS Security), the identities' keys readable by the service group only, as README
# "Install" sets them. Root only (mounts).
source "$(dirname "$0")/lib.sh"
source "$(dirname "$0")/brake_lib.sh"
# A domain no earlier process left Fast DDS port files of in /dev/shm: those are root's, 0644, and a port user
# nobody cannot write is a peer it cannot reach (docs/platform-notes.md). Ports of domain D: 7400 + 250 D + 0..249.
if d=$(fd_free_domain 220 230); then export FOCUSDEPTH_DDS_DOMAIN=$d; fi
fd_init "$@"
[[ $(id -u) -eq 0 ]] || { fd_log "SKIP: not root (the sandbox needs mount namespaces)"; exit 0; }
[[ -n ${FOCUSDEPTH_DDS_DOMAIN:-} ]] || fd_fail "no DDS domain 220-230 free of earlier port files in /dev/shm"
command -v setpriv >/dev/null || { fd_log "SKIP: no setpriv (util-linux)"; exit 0; }

SANDBOX=("$FD_LIB_DIR/sandbox_run.sh" "$FD_TMP:$FD_BUILD:$FD_SOURCE")
setpriv --reuid=65534 --regid=65534 --clear-groups -- test -x "$FD_BUILD/services/brake_monitor/brake_monitor" -a \
  -r "$FD_SOURCE/deploy/dds/local.xml" || { fd_log "SKIP: user nobody cannot reach $FD_BUILD or $FD_SOURCE"; exit 0; }
# Secured, with README "Install"'s recipe for the identities' keys (root's 0600 as focusdepth-pki makes them):
# a copy of the test PKI whose identities are the service group's (here nogroup), group-readable.
ROOT_PKI=$FOCUSDEPTH_DDS_SECURITY_DIR
cp -a "$ROOT_PKI" "$FD_TMP/pki"
chgrp -R nogroup "$FD_TMP/pki/identities"
chmod -R g+rX "$FD_TMP/pki/identities"
export FOCUSDEPTH_DDS_SECURITY_DIR=$FD_TMP/pki
brake_setup
brake_render "$FD_TMP/sweep" 0.8 20
chmod a+rx "$FD_TMP" "$FD_TMP/pki"
chmod -R a+rX "$FD_TMP/sweep" "$CONFIG"  # read by user nobody (read-only inside the sandbox)
shm_before=$(find /dev/shm -maxdepth 1 -user nobody | wc -l)

# Without the recipe the service cannot read its key: exit 2, the file named (what the journal would show).
rc=0
FOCUSDEPTH_DDS_SECURITY_DIR=$ROOT_PKI "${SANDBOX[@]}" "$FD_BUILD/services/brake_monitor/brake_monitor" \
  --config "$CONFIG" >"$FD_TMP/unreadable.out" 2>"$FD_TMP/unreadable.err" || rc=$?
[[ $rc -eq 2 ]] && grep -q 'key.pem' "$FD_TMP/unreadable.err" ||
  fd_fail "brake_monitor with a key it cannot read: exit $rc: $(cat "$FD_TMP/unreadable.err")"
fd_log "key unreadable by the service user: exit 2, $(grep -m1 key.pem "$FD_TMP/unreadable.err")"

fd_start fm0 "${SANDBOX[@]}" "$FD_BUILD/services/focus_measure/focus_measure" --config "$CONFIG" --worker-id 0
fd_start depth_fit "${SANDBOX[@]}" "$FD_BUILD/services/depth_fit/depth_fit" --config "$CONFIG"
fd_start brake "${SANDBOX[@]}" "$FD_BUILD/services/brake_monitor/brake_monitor" --config "$CONFIG"
for name in fm0 depth_fit brake; do
  fd_wait_line "$FD_TMP/$name.err" 'ready' 60 >/dev/null || fd_fail "$name did not start in the sandbox"
done
fd_start replay "${SANDBOX[@]}" "$CLI" replay "$FD_TMP/sweep/sweep.yaml" --workers 1 --sweeps 400 --rate 60 \
  --vehicle-speed 3 --discovery-timeout 60 --wait 0
fd_wait_line "$FD_TMP/brake.out" '^sweep ([3-9]|[1-9][0-9]+) .*(CLEAR|WARN|BRAKE)  ' 120 >/dev/null ||
  fd_fail "no decisions from the sandboxed pipeline"
fd_log "decision: $(grep -E -m1 '^sweep 3 ' "$FD_TMP/brake.out")"

# Fast DDS's files of these processes: in /dev/shm, the sandbox user's, writable by it alone. (Fast DDS 2.9 sets
# 0644 itself, whatever the umask: measured here under umask 077.)
mapfile -t shm < <(find /dev/shm -maxdepth 1 -user nobody -name 'fast*')
((${#shm[@]} > 0)) || fd_fail "no Fast DDS file of user nobody in /dev/shm"
loose=$(find "${shm[@]}" -maxdepth 0 -perm /022 | head -n 3)
[[ -z $loose ]] || fd_fail "Fast DDS files others may write: $(ls -l $loose)"
modes=$(stat -c '%a' "${shm[@]}" | sort | uniq -c | tr -s ' ' | tr '\n' ';')
fd_log "${#shm[@]} Fast DDS files in /dev/shm of user nobody (before: $shm_before), modes:$modes"

fd_stop replay || true  # its report is not waited for
for name in brake depth_fit fm0; do fd_stop "$name" || fd_fail "$name did not exit cleanly in the sandbox"; done
! grep -q 'DDS Security disabled' "$FD_TMP"/{fm0,depth_fit,brake}.err || fd_fail "a service ran unsecured"
! grep -Eiq 'read-only file system|permission denied' "$FD_TMP"/{fm0,depth_fit,brake}.err ||
  fd_fail "a service was refused a file: $(grep -Ehi 'read-only file system|permission denied' "$FD_TMP"/*.err)"
fd_log "PASS"
