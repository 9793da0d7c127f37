#!/usr/bin/env bash
# The Debian package: CPack builds focusdepth_<version>_<arch>.deb from the build tree (no rebuild), with the
# shared libraries' packages in Depends (dpkg-shlibdeps) and /etc/focusdepth/deployment.yaml a conffile; as root
# it is installed (dpkg -i: its postinst makes the services' system user), `focusdepth --version` and a short
# focusdepth-demo run from /usr, and it is purged again (dpkg -P, and the user this test made removed: the machine
# is left as it was). Without root only the package itself is checked, its maintainer scripts parsed.
source "$(dirname "$0")/lib.sh"
source "$(dirname "$0")/install_lib.sh"
FD_SECURITY=off  # the demo from /usr unsecured: no identities of this test's to install beside it
fd_init "$@"

VERSION=$(fd_project_version "$FD_SOURCE")
ARCH=$(dpkg --print-architecture)
(cd "$FD_TMP" && cpack -G DEB --config "$FD_BUILD/CPackConfig.cmake" -B "$FD_TMP/pkg" >"$FD_TMP/cpack.log" 2>&1) ||
  fd_fail "cpack: $(tail -n 20 "$FD_TMP/cpack.log")"
DEB=$FD_TMP/pkg/focusdepth_${VERSION}_${ARCH}.deb
[[ -f $DEB ]] || fd_fail "no $DEB: $(ls "$FD_TMP/pkg")"
fd_log "$(basename "$DEB"): $(du -h "$DEB" | cut -f1)"

dpkg-deb -f "$DEB" Depends >"$FD_TMP/depends"
for dep in libfastrtps libfastcdr libopencv-core libaravis-0.8 libusb-1.0 libyaml-cpp libgoogle-glog iproute2; do
  grep -q "$dep" "$FD_TMP/depends" || fd_fail "Depends lacks $dep: $(cat "$FD_TMP/depends")"
done
grep -q 'systemd-sysusers | adduser' "$FD_TMP/depends" || fd_fail "Depends lacks what postinst makes the user with"
dpkg-deb -e "$DEB" "$FD_TMP/control"
grep -qx /etc/focusdepth/deployment.yaml "$FD_TMP/control/conffiles" || fd_fail "deployment.yaml is no conffile"
for script in postinst postrm; do
  [[ -x $FD_TMP/control/$script ]] || fd_fail "no executable $script in the package's control"
  sh -n "$FD_TMP/control/$script" || fd_fail "$script: not valid sh"
done
dpkg -c "$DEB" | awk '{print $6}' >"$FD_TMP/contents"
for f in ./usr/bin/focusdepth ./usr/bin/focusdepth-demo ./usr/bin/lens_control ./usr/bin/acquisition \
         ./usr/bin/focus_measure ./usr/bin/depth_fit ./usr/bin/brake_monitor ./usr/bin/fake_camera \
         ./usr/bin/lens_emulator ./usr/lib/systemd/system/depth_fit.service ./etc/focusdepth/deployment.yaml \
         ./usr/share/focusdepth/dds/local.xml ./usr/share/focusdepth/scenes/approaching_obstacle.yaml \
         ./usr/lib/cmake/focusdepth/focusdepthConfig.cmake ./usr/include/focusdepth/dds/topics.hpp \
         ./usr/include/focusdepth/idl/focusdepth.h ./usr/share/doc/focusdepth/LICENSE \
         ./usr/lib/sysusers.d/focusdepth.conf ./usr/lib/udev/rules.d/70-focusdepth-lens-driver.rules; do
  grep -qx -- "$f" "$FD_TMP/contents" || fd_fail "$f is not in the package"
done
! grep -q '^\./usr/local' "$FD_TMP/contents" || fd_fail "the package installs to /usr/local"
dpkg-deb -x "$DEB" "$FD_TMP/root"
grep -q '^ExecStart=/usr/bin/depth_fit --config /etc/focusdepth/deployment.yaml' \
  "$FD_TMP/root/usr/lib/systemd/system/depth_fit.service" || fd_fail "depth_fit.service: not /usr/bin"
grep -q '^  profile_file: /usr/share/focusdepth/dds/local.xml' "$FD_TMP/root/etc/focusdepth/deployment.yaml" ||
  fd_fail "/etc/focusdepth/deployment.yaml does not name /usr/share/focusdepth/dds/local.xml"
# The postinst on the unpacked tree (DPKG_ROOT, as dpkg gives it for a root elsewhere): systemd-sysusers makes the
# services' user in that tree's etc/ from its usr/lib/sysusers.d, nothing on this machine. (/run/udev and
# /run/systemd/system decide the reloads: absent in a container, they are skipped.)
if command -v systemd-sysusers >/dev/null; then
  printf 'root:x:0:0:root:/root:/bin/bash\n' >"$FD_TMP/root/etc/passwd"
  printf 'root:x:0:\ndialout:x:20:\n' >"$FD_TMP/root/etc/group"
  DPKG_ROOT=$FD_TMP/root sh "$FD_TMP/control/postinst" configure >"$FD_TMP/postinst.log" 2>&1 ||
    fd_fail "postinst configure: $(cat "$FD_TMP/postinst.log")"
  entry=$(grep '^focusdepth:' "$FD_TMP/root/etc/passwd") || fd_fail "postinst made no user: $(cat "$FD_TMP/postinst.log")"
  fd_log "postinst (DPKG_ROOT): $entry"
fi

if [[ $(id -u) -ne 0 ]]; then
  fd_log "SKIP the dpkg -i part: not root (the package itself checked)"
  exit 0
fi
if dpkg -s focusdepth >/dev/null 2>&1; then
  fd_log "SKIP the dpkg -i part: a focusdepth package is installed already (not ours to replace)"
  exit 0
fi
# The postinst makes the services' system user; Debian leaves it on purge, this test removes it if it made it.
user_before=$(getent passwd focusdepth || true)
purge() {
  dpkg -P focusdepth >"$FD_TMP/purge.log" 2>&1 || fd_log "dpkg -P focusdepth: $(cat "$FD_TMP/purge.log")"
  if [[ -z $user_before ]] && getent passwd focusdepth >/dev/null; then
    userdel focusdepth >/dev/null 2>&1 || fd_log "userdel focusdepth failed"
    ! getent group focusdepth >/dev/null || groupdel focusdepth >/dev/null 2>&1 || true
  fi
}
trap 'purge; fd_cleanup' EXIT
dpkg -i "$DEB" >"$FD_TMP/dpkg.log" 2>&1 || fd_fail "dpkg -i: $(cat "$FD_TMP/dpkg.log")"
entry=$(getent passwd focusdepth) || fd_fail "dpkg -i made no user focusdepth: $(cat "$FD_TMP/dpkg.log")"
IFS=: read -r _ _ uid _ _ _ shell <<<"$entry"
((uid < 1000)) && [[ $shell == */nologin ]] || fd_fail "focusdepth is no system user without login: $entry"
fd_log "postinst made the services' user: $entry"
out=$(/usr/bin/focusdepth --version) || fd_fail "/usr/bin/focusdepth --version failed"
[[ $out == "focusdepth $VERSION" ]] || fd_fail "/usr/bin/focusdepth --version: '$out'"
mkdir "$FD_TMP/usrbin"  # the package's own executables (/usr/bin holds others)
dpkg -L focusdepth | grep '^/usr/bin/' | while read -r f; do ln -s "$f" "$FD_TMP/usrbin/"; done
fd_check_standard_options "$FD_TMP/usrbin" "$VERSION"
(cd "$FD_TMP" && DEMO_SWEEPS=8 DEMO_OUT=$FD_TMP/demo /usr/bin/focusdepth-demo >"$FD_TMP/demo.out" 2>&1) ||
  fd_fail "focusdepth-demo from /usr/bin: $(tail -n 20 "$FD_TMP/demo.out")"
grep -q "ends with BRAKE" "$FD_TMP/demo.out" || fd_fail "focusdepth-demo: $(tail -n 5 "$FD_TMP/demo.out")"
maps=$(ls "$FD_TMP/demo/depth" | wc -l)
((maps == 8)) || fd_fail "focusdepth-demo wrote $maps depth maps, want 8"
purge
! dpkg -s focusdepth >/dev/null 2>&1 || fd_fail "focusdepth still installed after dpkg -P"
[[ ! -e /usr/bin/focusdepth && ! -e /etc/focusdepth ]] || fd_fail "files left after dpkg -P"
[[ -n $user_before ]] || ! getent passwd focusdepth >/dev/null || fd_fail "user focusdepth left behind"
fd_log "installed, ran focusdepth --version and an 8-sweep focusdepth-demo from /usr, purged"
