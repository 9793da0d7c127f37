#!/usr/bin/env bash
# Helpers of the install tests (test_install_*.sh), sourced after lib.sh's fd_init.

# fd_check_standard_options BIN_DIR VERSION: every executable in BIN_DIR answers --version with "NAME VERSION"
# and --help with a usage ending in the standard options and the exit statuses, both on stdout with exit 0; an
# unknown option and a bad --log-level are exit 2 with one line naming them (program/program_main.hpp) — the
# compiled ones; the scripts have command lines of their own: focusdepth-demo answers --help and --version only,
# focusdepth-pki (DDS Security's openssl script, when installed) only has to be there and executable.
fd_check_standard_options() {
  local bin=$1 version=$2 exe name out rc count=0 elves=0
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
    [[ $(head -c 4 "$exe") == $'\x7fELF' ]] || continue  # a script (focusdepth-demo): its own command line
    [[ $out == *"--log-level error|warn|info|debug"*"Exit status: 0 success"*"3 device fault"* ]] ||
      fd_fail "$name --help lists neither --log-level nor the exit statuses: '$out'"
    fd_check_bad_option "$exe" "'--no-such-option'" --no-such-option
    fd_check_bad_option "$exe" "--log-level: 'loud' is not one of error|warn|info|debug" --log-level loud
    elves=$((elves + 1))
  done
  ((count >= 12)) || fd_fail "only $count executables in $bin"
  ((elves >= 12)) || fd_fail "only $elves of them programs of this build"
  fd_log "$count executables in $bin answer --version ($version) and --help; $elves the standard options"
}

# fd_check_bad_option EXE MESSAGE ARGS...: EXE ARGS exits 2 with nothing on stdout and one stderr line, an error
# line "... ERROR NAME...: ...MESSAGE...".
fd_check_bad_option() {
  local exe=$1 want=$2 name out rc=0; shift 2
  name=$(basename "$exe")
  out=$("$exe" "$@" 2>"$FD_TMP/stderr") || rc=$?
  [[ $rc -eq 2 ]] || fd_fail "$name $*: exit $rc, want 2: $(cat "$FD_TMP/stderr")"
  [[ -z $out ]] || fd_fail "$name $*: printed '$out' on stdout"
  [[ $(wc -l <"$FD_TMP/stderr") -eq 1 ]] || fd_fail "$name $*: not one line: $(cat "$FD_TMP/stderr")"
  grep -qF -- " ERROR $name" "$FD_TMP/stderr" && grep -qF -- "$want" "$FD_TMP/stderr" ||
    fd_fail "$name $*: '$(cat "$FD_TMP/stderr")' is not an error line naming $want"
}

# fd_project_version SOURCE_DIR: project(VERSION) of the top-level CMakeLists.txt.
fd_project_version() {
  sed -nE 's/^project\(focusdepth VERSION ([0-9.]+).*/\1/p' "$1/CMakeLists.txt"
}
