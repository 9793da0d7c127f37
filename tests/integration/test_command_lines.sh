#!/usr/bin/env bash
# The one command-line layer and the log, on every executable the build made (each fd_executable of the source
# tree): --help (usage, standard options, exit statuses on stdout, exit 0), --version, an unknown option and a bad
# --log-level (exit 2, one error line naming it); each service's bad values named, "--config=F" taken as
# "--config F"; error lines timestamped (UTC, ms) on a plain stderr and "<3>" (the journal's priority) when
# JOURNAL_STREAM names stderr; --log-level dropping and adding lines.
source "$(dirname "$0")/lib.sh"
source "$(dirname "$0")/install_lib.sh"
fd_init "$@"

# The built executables, gathered as one bin/ (links): every name fd_executable declares in the source tree.
BIN=$FD_TMP/bin
mkdir -p "$BIN"
mapfile -t names < <(grep -rhoE --include=CMakeLists.txt 'fd_executable\([a-z_]+' "$FD_SOURCE/services" \
  "$FD_SOURCE/tools" | sed 's/fd_executable(//' | sort -u)
((${#names[@]} >= 12)) || fd_fail "only ${#names[@]} fd_executable names in the source tree: ${names[*]}"
for name in "${names[@]}"; do
  exe=$(find "$FD_BUILD/services" "$FD_BUILD/tools" -name "$name" -type f -executable -not -path '*/CMakeFiles/*' |
    head -n 1)
  [[ -n $exe ]] || fd_fail "$name (fd_executable) is not built in $FD_BUILD"
  ln -s "$exe" "$BIN/$name"
done
fd_check_standard_options "$BIN" "$(fd_project_version "$FD_SOURCE")"

# expect_usage_error NAME MESSAGE ARGS...: exit 2, one error line "... ERROR NAME: MESSAGE".
expect_usage_error() {
  local name=$1 want=$2; shift 2
  fd_check_bad_option "$BIN/$name" "$name: $want" "$@"
  fd_log "$name $*: $(cat "$FD_TMP/stderr")"
}

CONFIG=$FD_TMP/deploy.yaml
fd_local_deployment "$CONFIG"
for service in acquisition brake_monitor depth_fit focus_measure lens_control; do
  extra=()
  [[ $service == focus_measure ]] && extra=(--worker-id 0)
  expect_usage_error "$service" "option '--config' is required" "${extra[@]}"
  expect_usage_error "$service" "option '--config' needs a value" "${extra[@]}" --config
  expect_usage_error "$service" "unknown option '--confg'" "${extra[@]}" --confg "$CONFIG"
  expect_usage_error "$service" "unexpected argument 'extra'" "${extra[@]}" --config "$CONFIG" extra
  # Both forms reach the deployment: its name in the message, not an unknown option.
  for form in "--config=$FD_TMP/none.yaml" "--config $FD_TMP/none.yaml"; do
    # shellcheck disable=SC2086
    fd_check_bad_option "$BIN/$service" "$service: $FD_TMP/none.yaml" "${extra[@]}" $form
  done
done
expect_usage_error acquisition "--sweeps: expected an integer >= 0, got 'abc' (see acquisition --help)" \
  --config "$CONFIG" --sweeps abc
expect_usage_error acquisition "--sweeps: expected an integer >= 0, got '-1'" --config="$CONFIG" --sweeps=-1
expect_usage_error focus_measure "--worker-id: expected an integer in [0, 65535], got 'x'" \
  --config "$CONFIG" --worker-id x
expect_usage_error focus_measure "--worker-id: expected an integer in [0, 65535], got '70000'" \
  --config "$CONFIG" --worker-id=70000
expect_usage_error focus_measure "option '--worker-id' is required" --config "$CONFIG"
expect_usage_error depth_fit "option '--png-dir' needs a value" --config "$CONFIG" --png-dir
expect_usage_error lens_control "option '--device' needs a value" --config "$CONFIG" --device
expect_usage_error brake_monitor "--log-level: 'loud' is not one of error|warn|info|debug" \
  --config "$CONFIG" --log-level=loud
expect_usage_error lens_command "--count: expected an integer in [1, 100000], got '0'" \
  --config "$CONFIG" --power 1 --count 0
expect_usage_error lens_emulator "--settle-ms: expected a number in [0, 60000], got 'soon'" --settle-ms soon
expect_usage_error dds_probe "option '--name' is required" --config "$CONFIG"
expect_usage_error frame_sink "--worker-id: expected an integer >= 0, got 'k'" --config "$CONFIG" --worker-id k
expect_usage_error fake_camera "--clock: 'noon' is not one of start|first-frame" --scene s.yaml --no-dds --focus-m 2 \
  --clock noon
expect_usage_error camera_probe "--frames: expected an integer >= 1, got '0'" --frames 0
expect_usage_error focusdepth "unknown command 'frobnicate'" frobnicate
fd_check_bad_option "$BIN/focusdepth" "focusdepth render: unknown option '--colour'" render --colour red

# The log's line forms: timestamped on a file; the journal's priority when JOURNAL_STREAM is that file.
err=$FD_TMP/plain.err
rc=0; "$BIN/depth_fit" --config "$FD_TMP/none.yaml" 2>"$err" || rc=$?
((rc == 2)) || fd_fail "depth_fit with no deployment: exit $rc"
grep -Eq "^[0-9]{4}-[0-9]{2}-[0-9]{2}T[0-9]{2}:[0-9]{2}:[0-9]{2}\.[0-9]{3}Z ERROR depth_fit: .*none\.yaml" \
  "$err" ||
  fd_fail "not a timestamped error line: $(cat "$err")"
now=$(date -u +%s)
stamp=$(date -u -d "$(cut -c1-19 "$err")" +%s)
((stamp <= now && now - stamp < 60)) ||
  fd_fail "the line's time $(cut -c1-24 "$err") is not UTC now ($(date -u +%FT%T))"
journal=$FD_TMP/journal.err
: >"$journal"
rc=0; JOURNAL_STREAM=$(stat -c %d:%i "$journal") "$BIN/depth_fit" --config "$FD_TMP/none.yaml" 2>>"$journal" || rc=$?
((rc == 2)) || fd_fail "depth_fit under JOURNAL_STREAM: exit $rc"
grep -Eq '^<3>depth_fit: .*none\.yaml' "$journal" || fd_fail "not a journal line: $(cat "$journal")"
fd_log "plain: $(cat "$err")"
fd_log "journal: $(cat "$journal")"

# --log-level: lens_emulator's info lines (serving, the count at the end) gone at warn; its debug line at debug.
emulate() {
  local name=$1; shift
  fd_start "$name" "$BIN/lens_emulator" "$@"
  fd_wait_line "$FD_TMP/$name.out" '^/dev/' 5 >/dev/null || fd_fail "$name printed no device"
  fd_stop "$name" || fd_fail "$name did not stop cleanly"
}
emulate emu_info
grep -q ' INFO lens_emulator: firmware ' "$FD_TMP/emu_info.err" || fd_fail "no info line: $(cat "$FD_TMP/emu_info.err")"
grep -q ' DEBUG ' "$FD_TMP/emu_info.err" && fd_fail "debug line at the default level: $(cat "$FD_TMP/emu_info.err")"
emulate emu_warn --log-level warn
[[ ! -s $FD_TMP/emu_warn.err ]] || fd_fail "lines below warn at --log-level warn: $(cat "$FD_TMP/emu_warn.err")"
emulate emu_debug --log-level=debug
grep -q ' DEBUG lens_emulator: version ' "$FD_TMP/emu_debug.err" ||
  fd_fail "no debug line: $(cat "$FD_TMP/emu_debug.err")"
fd_log "${#names[@]} executables; services' bad values, --config=F, log forms and levels checked"
