#!/usr/bin/env bash
# in_loopback_netns.sh CMD [ARGS...]: runs CMD in a new network namespace that has only loopback (brought up),
# so whatever it starts can send nothing beyond this host. As root it uses `unshare -n`; otherwise a user
# namespace (`unshare -rn`). Already inside one (FOCUSDEPTH_IN_NETNS=1): runs CMD as is.
set -euo pipefail
if [[ "${FOCUSDEPTH_IN_NETNS:-}" == 1 ]]; then
  exec "$@"
fi
flags=(-n)
[[ $(id -u) -eq 0 ]] || flags=(-rn)
exec unshare "${flags[@]}" -- env FOCUSDEPTH_IN_NETNS=1 bash -c 'ip link set lo up && exec "$@"' bash "$@"
