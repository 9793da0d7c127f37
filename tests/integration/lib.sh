#!/usr/bin/env bash
# Shared helpers for tests/integration/test_*.sh. Source it first thing:
#   source "$(dirname "$0")/lib.sh"; fd_init "$@"
# fd_init re-runs the script inside a loopback-only network namespace (in_loopback_netns.sh), picks a DDS domain
# of its own (shared memory crosses namespaces; other runs share the machine), makes a scratch folder, and stops
# every process fd_start started when the script exits.
set -euo pipefail

FD_LIB_DIR=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)

# fd_init BUILD_DIR SOURCE_DIR: sets FD_BUILD, FD_SOURCE, FD_TMP, FOCUSDEPTH_DDS_DOMAIN. Every process the test
# starts runs with DDS Security (FOCUSDEPTH_DDS_SECURITY_DIR = the build tree's test PKI, fd_security_pki), unless
# the test set FD_SECURITY=off before fd_init: then FOCUSDEPTH_DDS_SECURITY=off.
fd_init() {
  if [[ "${FOCUSDEPTH_IN_NETNS:-}" != 1 ]]; then
    exec "$FD_LIB_DIR/in_loopback_netns.sh" bash "$0" "$@"
  fi
  [[ $# -ge 2 ]] || { echo "usage: $0 BUILD_DIR SOURCE_DIR" >&2; exit 2; }
  FD_BUILD=$(cd "$1" && pwd)
  FD_SOURCE=$(cd "$2" && pwd)
  FD_TMP=$(mktemp -d "${TMPDIR:-/tmp}/fd_$(basename "$0" .sh).XXXXXX")
  if [[ -z ${FOCUSDEPTH_DDS_DOMAIN:-} ]]; then
    FOCUSDEPTH_DDS_DOMAIN=$(fd_free_domain 100 219) || { echo "$0: no DDS domain 100-219 free of stale port files" >&2; exit 1; }
  fi
  export FOCUSDEPTH_DDS_DOMAIN
  # The simulated camera sees the emulated lens itself, not the LensState acquisition triggers on
  # (common/lens/emulated_lens_optics.hpp); set FD_LENS_OPTICS=dds to follow DDS only.
  if [[ ${FD_LENS_OPTICS:-shared} == shared ]]; then
    export FOCUSDEPTH_SIM_LENS_STATE=$FD_TMP/emulated_lens_optics
  else
    unset FOCUSDEPTH_SIM_LENS_STATE
  fi
  FD_PIDS=()
  FD_NAMES=()
  trap fd_cleanup EXIT
  if [[ ${FD_SECURITY:-on} == off ]]; then
    export FOCUSDEPTH_DDS_SECURITY=off
    unset FOCUSDEPTH_DDS_SECURITY_DIR
  else
    FOCUSDEPTH_DDS_SECURITY_DIR=$(fd_security_pki) || exit 1
    export FOCUSDEPTH_DDS_SECURITY_DIR
  fi
}

# fd_free_domain LOW HIGH: prints a random DDS domain in LOW..HIGH none of whose Fast DDS ports (7400 + 250 D + 0..249)
# has a file in /dev/shm. A participant SIGKILLed by an earlier test leaves its port segment and semaphore there, and a
# new participant that reuses that port may stay deaf to a peer (docs/platform-notes.md: suspected in the clean
# clones' test_acquisition_sweep failures, whose random domain matched an earlier test's in ~40 % of runs).
fd_free_domain() {
  local low=$1 high=$2 used d p n tries
  used=" $(ls /dev/shm 2>/dev/null | sed -n 's/^\(sem\.\)\{0,1\}fastrtps_port\([0-9]*\).*/\2/p' | sort -un | tr '\n' ' ')"
  for ((tries = 0; tries < 200; ++tries)); do
    d=$((low + RANDOM % (high - low + 1)))
    p=$((7400 + 250 * d))
    n=0
    for u in $used; do ((u >= p && u < p + 250)) && { n=1; break; }; done
    ((n == 0)) && { echo "$d"; return 0; }
  done
  return 1
}

# fd_security_pki: prints the folder of the test PKI, every role's identity (workers 0-3) made by
# `focusdepth-pki services` into the build tree once and reused (it re-issues only what changed or expires).
fd_security_pki() {
  local dir=$FD_BUILD/security-pki
  # One maker at a time: tests of two build trees never share it, two tests of one may start together.
  if ! (flock 9 && "$FD_SOURCE/deploy/security/focusdepth-pki" services "$dir" --workers 4 2>"$FD_TMP/pki.err") \
      9>"$FD_BUILD/security-pki.lock"; then
    fd_log "focusdepth-pki services $dir failed: $(cat "$FD_TMP/pki.err")"
    return 1
  fi
  echo "$dir"
}

fd_log() { echo "[$(basename "$0" .sh)] $*" >&2; }

# fd_fail MESSAGE: prints MESSAGE and the logs of every started process, exits 1: the last 30 lines of each, then
# what DDS discovery told each process about its peers (the "dds trace … participant" lines, see fd_start).
fd_fail() {
  fd_log "FAIL: $*"
  local i f
  for i in "${!FD_NAMES[@]}"; do
    for f in "$FD_TMP/${FD_NAMES[$i]}.out" "$FD_TMP/${FD_NAMES[$i]}.err"; do
      [[ -s "$f" ]] || continue
      echo "--- $(basename "$f") (last 30 lines)" >&2
      { grep -v ' INFO dds trace ' "$f" || true; } | tail -n 30 >&2
    done
  done
  for i in "${!FD_NAMES[@]}"; do
    f="$FD_TMP/${FD_NAMES[$i]}.err"
    grep -q ' INFO dds trace [^:]*: participant ' "$f" 2>/dev/null || continue
    echo "--- ${FD_NAMES[$i]}: DDS peers (first 40)" >&2
    { grep ' INFO dds trace [^:]*: participant ' "$f" || true; } | head -n 40 >&2 || true
  done
  exit 1
}

# fd_start NAME CMD [ARGS...]: starts CMD in the background, stdout to $FD_TMP/NAME.out, stderr to NAME.err. Its DDS
# participants log what discovery and security tell them (FOCUSDEPTH_DDS_TRACE=discovery; FD_DDS_TRACE= turns it
# off), so that a failure shows which peer a process never discovered or authenticated.
fd_start() {
  local name=$1; shift
  FOCUSDEPTH_DDS_TRACE=${FD_DDS_TRACE-discovery} "$@" >"$FD_TMP/$name.out" 2>"$FD_TMP/$name.err" &
  FD_PIDS+=("$!")
  FD_NAMES+=("$name")
}

# fd_pid NAME: the pid fd_start recorded.
fd_pid() {
  local i
  for i in "${!FD_NAMES[@]}"; do
    [[ "${FD_NAMES[$i]}" == "$1" ]] && { echo "${FD_PIDS[$i]}"; return 0; }
  done
  return 1
}

# fd_wait_line FILE REGEX TIMEOUT_S: waits until a line of FILE matches REGEX (extended); prints it.
fd_wait_line() {
  local file=$1 regex=$2 timeout=$3 end=$((SECONDS + $3))
  while ((SECONDS <= end)); do
    if [[ -f "$file" ]] && grep -Eq -- "$regex" "$file"; then
      grep -E -m1 -- "$regex" "$file"
      return 0
    fi
    sleep 0.05
  done
  fd_log "no line matching '$regex' in $file within ${timeout}s"
  return 1
}

# fd_stop NAME [TIMEOUT_S]: SIGTERM, wait up to TIMEOUT_S (default 10), then SIGKILL. Returns the exit status
# (143 = killed by the TERM itself, i.e. no handler), or 124 if it had to be killed.
fd_stop() {
  local pid status=0 end
  pid=$(fd_pid "$1") || return 0
  end=$((SECONDS + ${2:-10}))
  kill -TERM "$pid" 2>/dev/null || true
  while kill -0 "$pid" 2>/dev/null && ((SECONDS <= end)); do sleep 0.05; done
  if kill -0 "$pid" 2>/dev/null; then
    kill -KILL "$pid" 2>/dev/null || true
    wait "$pid" 2>/dev/null || true
    return 124
  fi
  wait "$pid" 2>/dev/null || status=$?
  return "$status"
}

# fd_alive NAME: true while the process runs.
fd_alive() { local pid; pid=$(fd_pid "$1") && kill -0 "$pid" 2>/dev/null; }

# fd_expect_fail NAME REGEX CMD...: CMD exits 2 and its stderr is one line matching REGEX (a tool's bad-input contract).
fd_expect_fail() { fd_expect_exit 2 "$@"; }
# fd_expect_fault NAME REGEX CMD...: the same with exit 3, a device fault (a lens or camera absent, silent, failing).
fd_expect_fault() { fd_expect_exit 3 "$@"; }
fd_expect_exit() {
  local want=$1 name=$2 regex=$3 rc=0; shift 3
  "$@" >"$FD_TMP/$name.out" 2>"$FD_TMP/$name.err" || rc=$?
  [[ $rc -eq $want ]] || fd_fail "$name: exit $rc, expected $want: $(cat "$FD_TMP/$name.err")"
  [[ $(wc -l <"$FD_TMP/$name.err") -eq 1 ]] || fd_fail "$name: not one message: $(cat "$FD_TMP/$name.err")"
  grep -Eq -- "$regex" "$FD_TMP/$name.err" || fd_fail "$name: message '$(cat "$FD_TMP/$name.err")' !~ $regex"
  fd_log "$name: $(cat "$FD_TMP/$name.err")"
}

# fd_local_deployment OUT [SED_ARGS…]: deploy/config/local.yaml copied to OUT with its DDS profile path made
# absolute (it is relative to deploy/config/), then edited by sed -E with SED_ARGS (e.g. -e 's/…/…/').
fd_local_deployment() {
  local out=$1; shift
  sed -E -e "s|^(  profile_file:) \.\./dds/|\1 $FD_SOURCE/deploy/dds/|" "$@" "$FD_SOURCE/deploy/config/local.yaml" >"$out"
  grep -q "profile_file: $FD_SOURCE/deploy/dds/" "$out" || fd_fail "fd_local_deployment: no profile_file in local.yaml"
}

# fd_sweep_section PLANES: prints a deployment's sweep: section, the 0.5–10 m depth-of-field plan sub-sampled to
# PLANES planes (append it to a fd_local_deployment copy).
fd_sweep_section() {
  printf '\nsweep:\n  plan: depth_of_field\n  near_m: 0.5\n  far_m: 10.0\n  subsample: %s\n' "$1"
}

fd_cleanup() {
  local status=$? i
  for i in "${!FD_PIDS[@]}"; do
    kill -TERM "${FD_PIDS[$i]}" 2>/dev/null || true
  done
  for i in "${!FD_PIDS[@]}"; do
    wait "${FD_PIDS[$i]}" 2>/dev/null || true
  done
  if [[ $status -eq 0 && -z "${FD_KEEP_TMP:-}" ]]; then rm -rf "$FD_TMP"; else fd_log "logs kept in $FD_TMP"; fi
}
