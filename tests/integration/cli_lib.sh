#!/usr/bin/env bash
# Helpers for the offline CLI tests (test_cli_*.sh): no sockets, so no network namespace.
#   source "$(dirname "$0")/cli_lib.sh"; cli_init "$@"
set -euo pipefail

# cli_init BUILD_DIR SOURCE_DIR: sets FD (the focusdepth binary), SRC, T (a scratch folder removed on exit).
cli_init() {
  [[ $# -ge 2 ]] || { echo "usage: $0 BUILD_DIR SOURCE_DIR" >&2; exit 2; }
  FD=$(cd "$1" && pwd)/tools/focusdepth/focusdepth
  SRC=$(cd "$2" && pwd)
  [[ -x "$FD" ]] || { echo "$0: $FD not built" >&2; exit 1; }
  T=$(mktemp -d)
  trap 'rm -rf "$T"' EXIT
  PY=/usr/bin/python3  # Debian's, with numpy and cv2 (docs/platform-notes.md)
  FAILS=0
}

cli_log() { echo "[$(basename "$0" .sh)] $*" >&2; }
cli_fail() { cli_log "FAIL: $*"; FAILS=$((FAILS + 1)); }

# A small scene: two noise-textured planes, the left half at 1.0 m and the right half at 2.5 m, 160×120.
cli_write_two_plane_scene() {
  cat > "$1" <<'YAML'
image: {width: 160, height: 120}
camera: {hfov_deg: 23.7}
noise: {full_well_e: 10000, read_noise_e: 6, exposure: 0.8}
seed: 5
layers:
  - name: far_half
    distance_m: 2.5
    size_m: [0.60, 0.90]
    center_m: [0.30, 0.0]
    texture: {noise: {scale_px: 2, seed: 3}}
  - name: near_half
    distance_m: 1.0
    size_m: [0.21, 0.36]
    center_m: [-0.105, 0.0]
    texture: {noise: {scale_px: 2, seed: 4}}
YAML
}

# expect_input_error NAME EXPECTED_SUBSTRING... -- COMMAND...: exit code 2, exactly one stderr line with every
# substring, and no output folder $T/out_NAME nor any staging leftover beside it.
expect_input_error() {
  local name=$1; shift
  local wants=()
  while [[ $1 != -- ]]; do wants+=("$1"); shift; done
  shift
  local out="$T/out_$name" err="$T/err_$name" rc=0
  "$@" -o "$out" >/dev/null 2>"$err" || rc=$?
  if [[ $rc -ne 2 ]]; then cli_fail "$name: exit code $rc, want 2 ($(cat "$err"))"; return; fi
  if [[ $(wc -l < "$err") -ne 1 ]]; then cli_fail "$name: want one message line, got: $(cat "$err")"; fi
  for w in "${wants[@]}"; do
    grep -qF -- "$w" "$err" || cli_fail "$name: message lacks '$w': $(cat "$err")"
  done
  [[ ! -e "$out" ]] || cli_fail "$name: output folder $out was left behind"
  if ls -A "$T" | grep -q "^\.out_$name"; then cli_fail "$name: staging files left: $(ls -A "$T" | grep "^\.out_$name")"; fi
  cli_log "ok: $name → $(cat "$err")"
}
