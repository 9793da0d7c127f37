#!/usr/bin/env bash
# sandbox_run.sh KEEP_DIRS CMD [ARGS...]: CMD confined as deploy/systemd's units confine the services, approximated
# without systemd (test_systemd_sandbox.sh; root only): a mount namespace of its own in which / is read-only
# (ProtectSystem=strict: /dev with /dev/shm, /proc and /sys are mounts of their own and stay as they are), /tmp an
# empty tmpfs (PrivateTmp), /home and /root inaccessible (ProtectHome), then CMD as user nobody with no groups, no
# capabilities, no new privileges (User=, CapabilityBoundingSet=, NoNewPrivileges=) and umask 077 (UMask=).
# KEEP_DIRS (colon-separated: the build and source trees, the test's folder) stay visible where the tmpfs would
# hide them, read-only. CMD replaces this process (same pid: a SIGTERM to it reaches CMD).
set -euo pipefail
keep=$1
shift
exec unshare -m --propagation private -- bash -c '
  set -euo pipefail
  IFS=: read -r -a keep <<<"$1"
  shift
  mount --rbind / /mnt                                   # the original tree, to bind KEEP_DIRS back from
  mount -t tmpfs -o mode=1777 tmpfs /tmp
  mount -t tmpfs -o mode=000 tmpfs /home
  mount -t tmpfs -o mode=000 tmpfs /root
  for d in "${keep[@]}"; do
    [[ -d /mnt$d ]] || continue
    mkdir -p "$d" 2>/dev/null || true
    mount --bind "/mnt$d" "$d"
    mount -o remount,bind,ro "$d"
  done
  umount -l /mnt
  mount -o remount,bind,ro /
  umask 077
  exec setpriv --reuid=65534 --regid=65534 --clear-groups --no-new-privs --inh-caps=-all --bounding-set=-all -- "$@"
' bash "$keep" "$@"
