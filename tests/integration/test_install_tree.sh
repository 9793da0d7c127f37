#!/usr/bin/env bash
# `cmake --install` to a temporary prefix gives a tree that works without the source tree: every executable in
# bin/ answers --help and --version (the project's version), the systemd units start them from that bin/ with
# the deployment in etc/focusdepth, whose DDS profile and scene are the installed ones in share/focusdepth, and
# the CLI takes its data files from share/focusdepth (not the source tree it was built from).
source "$(dirname "$0")/lib.sh"
source "$(dirname "$0")/install_lib.sh"
fd_init "$@"

PREFIX=$FD_TMP/prefix
cmake --install "$FD_BUILD" --prefix "$PREFIX" >"$FD_TMP/install.log" || fd_fail "cmake --install: $(tail -n 5 "$FD_TMP/install.log")"
VERSION=$(fd_project_version "$FD_SOURCE")
[[ -n $VERSION ]] || fd_fail "no project(VERSION) in $FD_SOURCE/CMakeLists.txt"
fd_check_standard_options "$PREFIX/bin" "$VERSION"

# The units: ExecStart at this prefix's bin/, the deployment at etc/ of the prefix (/etc for /usr: test_install_deb).
for unit in acquisition brake_monitor depth_fit focus_measure@ lens_control; do
  f=$PREFIX/lib/systemd/system/$unit.service
  [[ -f $f ]] || fd_fail "no $f"
  exe=${unit%@}
  grep -Eq "^ExecStart=$PREFIX/bin/$exe --config $PREFIX/etc/focusdepth/deployment.yaml( |$)" "$f" ||
    fd_fail "$unit.service: $(grep ExecStart "$f")"
  [[ -x $PREFIX/bin/$exe ]] || fd_fail "$unit.service starts $PREFIX/bin/$exe, which is not installed"
done
[[ -f $PREFIX/lib/systemd/system/focusdepth.target ]] || fd_fail "no focusdepth.target"
! grep -rq '@FOCUSDEPTH_' "$PREFIX/lib/systemd/system" || fd_fail "unit with an unfilled @FOCUSDEPTH_...@"
# systemd's own check (syntax, and that each ExecStart is an executable), where systemd-analyze is installed.
if command -v systemd-analyze >/dev/null; then
  (cd "$PREFIX/lib/systemd/system" && systemd-analyze verify --man=no ./*.service ./focusdepth.target) \
    >"$FD_TMP/verify.log" 2>&1 || fd_fail "systemd-analyze verify: $(cat "$FD_TMP/verify.log")"
  [[ ! -s $FD_TMP/verify.log ]] || fd_fail "systemd-analyze verify warns: $(cat "$FD_TMP/verify.log")"
else
  fd_log "no systemd-analyze: the units' syntax is not verified"
fi

# The deployment: the installed profile and scene, which exist, and every service accepts it.
DEPLOY=$PREFIX/etc/focusdepth/deployment.yaml
grep -q "^  profile_file: $PREFIX/share/focusdepth/dds/local.xml " "$DEPLOY" || fd_fail "deployment.yaml: $(grep profile_file "$DEPLOY")"
scene=$(sed -nE 's/^  file: ([^ ]+).*/\1/p' "$DEPLOY")
[[ $scene == "$PREFIX/share/focusdepth/scenes/"* && -f $scene ]] || fd_fail "deployment.yaml's scene '$scene'"
for f in dds/local.xml dds/loopback.xml dds/cross_host.xml config/local.yaml scenes/checkerboard.yaml idl/focusdepth.idl; do
  [[ -f $PREFIX/share/focusdepth/$f ]] || fd_fail "share/focusdepth/$f not installed"
done
fake=$("$PREFIX/bin/fake_camera" --config "$DEPLOY" --focus-m 2 --render-only "$FD_TMP/frame.png" 2>&1) ||
  fd_fail "fake_camera with the installed deployment: $fake"
[[ -s $FD_TMP/frame.png ]] || fd_fail "fake_camera rendered nothing from the installed scene"

# The CLI's data files come from share/: a broken installed checkerboard scene is the one it complains about.
echo "not: [a scene" >"$PREFIX/share/focusdepth/scenes/checkerboard.yaml"
rc=0
"$PREFIX/bin/focusdepth" calibrate -o "$FD_TMP/optics.yaml" >"$FD_TMP/calibrate.out" 2>"$FD_TMP/calibrate.err" || rc=$?
[[ $rc -eq 2 ]] || fd_fail "focusdepth calibrate on a broken installed scene: exit $rc: $(cat "$FD_TMP/calibrate.err")"
grep -q "$PREFIX/share/focusdepth/scenes/checkerboard.yaml" "$FD_TMP/calibrate.err" ||
  fd_fail "focusdepth calibrate did not read the installed scene: $(cat "$FD_TMP/calibrate.err")"
fd_log "installed tree in $PREFIX: units, deployment and data files check out"
