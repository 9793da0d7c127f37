#!/usr/bin/env bash
# Helpers of the install tests (test_install_*.sh), sourced after lib.sh's fd_init.

# fd_check_standard_options BIN_DIR VERSION: every executable in BIN_DIR answers --version with "NAME VERSION"
# and --help with a usage, both on stdout with exit 0. focusdepth-pki (DDS Security's openssl script, when
# installed) has a command line of its own: it only has to be there and executable.
fd_check_standard_options() {
  local bin=$1 version=$2 exe name out rc count=0
  for exe in "$bin"/*; do
    [[ -x $exe && -f $exe ]] || continue
    name=$(basename "$exe")
    [[ $name == focusdepth-pki ]] && continue
    rc=0; out=$("$exe" --version 2>"$FD_TMP/stderr") || rc=$?
    [[ $rc -eq 0 ]] || fd_fail "$name --version: exit $rc: $(cat "$FD_TMP/stderr")"
    [[ $out == "$name $version" ]] || fd_fail "$name --version printed '$out', want '$name $version'"
    rc=0; out=$("$exe" --help 2>"$FD_TMP/stderr") || rc=$?
    [[ $rc -eq 0 ]] || fd_fail "$name --help: exit $rc: $(cat "$FD_TMP/stderr")"
    [[ $out == *"usage: "* ]] || fd_fail "$name --help printed no usage on stdout: '$out'"
    count=$((count + 1))
  done
  ((count >= 12)) || fd_fail "only $count executables in $bin"
  fd_log "$count executables in $bin answer --version ($version) and --help"
}

# fd_project_version SOURCE_DIR: project(VERSION) of the top-level CMakeLists.txt.
fd_project_version() {
  sed -nE 's/^project\(focusdepth VERSION ([0-9.]+).*/\1/p' "$1/CMakeLists.txt"
}
