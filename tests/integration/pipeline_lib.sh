#!/usr/bin/env bash
# Helpers of the pipeline and brake tests, on top of lib.sh (source lib.sh first).

# fd_kill9 NAME: kills the process fd_start started as NAME with SIGKILL (a crash), waits for it, and removes the
# shared memory it can no longer clean: its fast_datasharing_* segments (the GUID prefix carries the pid's low 16
# bits, little endian, in bytes 4-5) and the SHM transport's orphaned ports (`fastdds shm clean`).
fd_kill9() {
  local pid lo hi
  pid=$(fd_pid "$1") || return 0
  kill -KILL "$pid" 2>/dev/null || true
  wait "$pid" 2>/dev/null || true
  lo=$(printf '%02x' $((pid & 0xff)))
  hi=$(printf '%02x' $(((pid >> 8) & 0xff)))
  rm -f /dev/shm/fast_datasharing_01.0f.??.??."$lo"."$hi".*
  fastdds shm clean >/dev/null 2>&1 || true
}

# fd_lines FILE: the number of lines FILE has now (0 if missing).
fd_lines() { [[ -f $1 ]] && wc -l <"$1" || echo 0; }

# fd_wait_line_after FILE N REGEX TIMEOUT_S: like fd_wait_line, among the lines after the first N.
fd_wait_line_after() {
  local file=$1 skip=$2 regex=$3 end=$((SECONDS + $4))
  while ((SECONDS <= end)); do
    if tail -n +"$((skip + 1))" "$file" 2>/dev/null | grep -Eq -- "$regex"; then
      tail -n +"$((skip + 1))" "$file" | grep -E -m1 -- "$regex"
      return 0
    fi
    sleep 0.02
  done
  fd_log "no new line matching '$regex' in $file within $4 s"
  return 1
}
