#!/usr/bin/env bash
# The systemd side of the installed tree, checked offline (this machine need not run systemd): `cmake --install` to
# a temporary prefix, then `systemd-analyze verify` on every unit as installed (ExecStart at that prefix's bin/,
# which must be an executable; focus_measure@ as an instance, since a template alone is not checked), no warning
# allowed; each unit's settings (Type=notify, User=focusdepth, the hardening, the watchdog on brake_monitor and
# depth_fit only, dialout for lens_control only, nothing that hides /dev/shm from Fast DDS);
# `systemd-analyze security --offline` exposure below a bound (main's units before this: 9.6 UNSAFE);
# the sysusers.d file applied by systemd-sysusers to an empty root of this test's (a system user, no login, not in
# dialout); the udev rule's ids are the lens code's. No root side effects: nothing outside $FD_TMP is written.
source "$(dirname "$0")/lib.sh"
FD_SECURITY=off  # no process of this test joins DDS
fd_init "$@"

command -v systemd-analyze >/dev/null || { fd_log "SKIP: no systemd-analyze (package systemd)"; exit 0; }
PREFIX=$FD_TMP/prefix
cmake --install "$FD_BUILD" --prefix "$PREFIX" >"$FD_TMP/install.log" ||
  fd_fail "cmake --install: $(tail -n 5 "$FD_TMP/install.log")"
UNITS=$PREFIX/lib/systemd/system
SERVICES=(lens_control acquisition focus_measure@0 depth_fit brake_monitor)
MAX_EXPOSURE=5.0

# unit_file NAME: the installed file of NAME (an instance's template).
unit_file() { local n=$1; [[ $n == *@* ]] && n=${n%@*}@; echo "$UNITS/$n.service"; }
# has UNIT LINE: the unit holds LINE exactly.
has() { grep -qx -- "$2" "$(unit_file "$1")" || fd_fail "$1.service lacks '$2'"; }

# systemd's own parser on the installed units, each as systemd would load it (an instance from its template).
verify_args=()
for s in "${SERVICES[@]}"; do verify_args+=("$UNITS/$s.service"); done
verify_args+=("$UNITS/focusdepth.target")
systemd-analyze verify --man=no "${verify_args[@]}" >"$FD_TMP/verify.log" 2>&1 ||
  fd_fail "systemd-analyze verify: $(cat "$FD_TMP/verify.log")"
[[ ! -s $FD_TMP/verify.log ]] || fd_fail "systemd-analyze verify warns: $(cat "$FD_TMP/verify.log")"
# verify is meaningful: a misspelt setting in the same place is reported.
sed 's/^Type=notify$/Type=notifyy/' "$UNITS/depth_fit.service" >"$FD_TMP/broken.service"
systemd-analyze verify --man=no "$FD_TMP/broken.service" >"$FD_TMP/broken.log" 2>&1 || true
grep -q 'notifyy' "$FD_TMP/broken.log" || fd_fail "verify did not notice Type=notifyy: $(cat "$FD_TMP/broken.log")"
fd_log "systemd-analyze verify: ${#verify_args[@]} units, no warning"

for s in "${SERVICES[@]}"; do
  exe=${s%@*}
  f=$(unit_file "$s")
  grep -Eq "^ExecStart=$PREFIX/bin/$exe --config $PREFIX/etc/focusdepth/deployment.yaml( |$)" "$f" ||
    fd_fail "$s: $(grep ExecStart "$f")"
  for line in Type=notify User=focusdepth Group=focusdepth NoNewPrivileges=yes ProtectSystem=strict ProtectHome=yes \
              PrivateTmp=yes RemoveIPC=no Wants=network-online.target After=network-online.target \
              Restart=on-failure RestartPreventExitStatus=2; do
    has "$s" "$line"
  done
  # Fast DDS's shared memory is /dev/shm: nothing may hide it, make it read-only, or delete it behind the others.
  ! grep -Eq '^(PrivateDevices=(yes|true|1)|DynamicUser=(yes|true|1)|RemoveIPC=(yes|true|1)|(InaccessiblePaths|TemporaryFileSystem|ReadOnlyPaths)=.*/dev)' "$f" ||
    fd_fail "$s.service hides or removes /dev/shm: $(grep -E 'PrivateDevices|DynamicUser|RemoveIPC|Paths=|TemporaryFileSystem' "$f")"
  case $exe in
    brake_monitor | depth_fit) grep -Eq '^WatchdogSec=[1-9][0-9]*s$' "$f" || fd_fail "$s.service: no WatchdogSec" ;;
    *) ! grep -q '^WatchdogSec=' "$f" || fd_fail "$s.service has a watchdog its loop does not kick" ;;
  esac
  case $exe in
    lens_control) has "$s" SupplementaryGroups=dialout ;;
    *) ! grep -q '^SupplementaryGroups=' "$f" || fd_fail "$s.service has groups it does not need" ;;
  esac
  exposure=$(systemd-analyze security --offline=yes "$UNITS/$s.service" 2>&1 | tail -n 1)
  level=$(sed -nE 's/.*exposure level for [^:]+: ([0-9.]+) .*/\1/p' <<<"$exposure")
  [[ -n $level ]] || fd_fail "systemd-analyze security $s: $exposure"
  awk -v l="$level" -v m="$MAX_EXPOSURE" 'BEGIN { exit !(l <= m) }' || fd_fail "$s.service: exposure $level > $MAX_EXPOSURE"
  fd_log "$s.service: $(grep -E '^(Type|WatchdogSec|SupplementaryGroups)=' "$f" | tr '\n' ' ')exposure $level"
done
has acquisition After=lens_control.service  # started once lens_control said READY=1

# The user: systemd-sysusers applies the installed file to an empty root (its own etc/passwd, group, shadow).
SYSUSERS=$PREFIX/lib/sysusers.d/focusdepth.conf
[[ -f $SYSUSERS ]] || fd_fail "no $SYSUSERS"
if command -v systemd-sysusers >/dev/null; then
  ROOT=$FD_TMP/root
  mkdir -p "$ROOT/etc"
  printf 'root:x:0:0:root:/root:/bin/bash\n' >"$ROOT/etc/passwd"
  printf 'root:x:0:\ndialout:x:20:\n' >"$ROOT/etc/group"
  systemd-sysusers --root="$ROOT" "$SYSUSERS" >"$FD_TMP/sysusers.log" 2>&1 ||
    fd_fail "systemd-sysusers: $(cat "$FD_TMP/sysusers.log")"
  entry=$(grep '^focusdepth:' "$ROOT/etc/passwd") || fd_fail "no focusdepth user made: $(cat "$FD_TMP/sysusers.log")"
  IFS=: read -r _ _ uid gid _ home shell <<<"$entry"
  ((uid > 0 && uid < 1000)) || fd_fail "focusdepth is not a system user: $entry"
  [[ $shell == */nologin && $home == /nonexistent ]] || fd_fail "focusdepth can log in or has a home: $entry"
  grep -q "^focusdepth:x:$gid:" "$ROOT/etc/group" || fd_fail "no group focusdepth ($gid): $(cat "$ROOT/etc/group")"
  ! grep -Eq '^dialout:.*focusdepth' "$ROOT/etc/group" || fd_fail "focusdepth is in dialout (only lens_control gets it)"
  fd_log "systemd-sysusers: $entry"
else
  fd_log "no systemd-sysusers: the sysusers.d file is not applied"
fi

# The udev rule: installed, for the USB device and its tty, with the ids lens_control's USB discovery matches.
RULE=$PREFIX/lib/udev/rules.d/70-focusdepth-lens-driver.rules
[[ -f $RULE ]] || fd_fail "no $RULE"
vendor=$(sed -nE 's/.*kVendorId = 0x([0-9A-Fa-f]{4}).*/\1/p' "$FD_SOURCE/common/lens/usb_transport.hpp" | tr A-F a-f)
product=$(sed -nE 's/.*kProductId = 0x([0-9A-Fa-f]{4}).*/\1/p' "$FD_SOURCE/common/lens/usb_transport.hpp" | tr A-F a-f)
[[ $vendor == 03eb && $product == 2018 ]] || fd_fail "usb_transport.hpp's ids: '$vendor:$product'"
for subsystem in usb tty; do
  line=$(grep -E "^SUBSYSTEM==\"$subsystem\"" "$RULE") || fd_fail "$RULE: no rule for $subsystem"
  for key in "idVendor}==\"$vendor\"" "idProduct}==\"$product\"" 'GROUP="dialout"' 'MODE="0660"'; do
    [[ $line == *"$key"* ]] || fd_fail "$RULE's $subsystem rule lacks $key: $line"
  done
done
# Every line is a comment, blank, or KEY==/KEY= pairs udev knows the form of (no udevadm verify in systemd 252).
bad=$(grep -Ev '^(#.*|)$' "$RULE" | tr ',' '\n' | sed 's/^ *//' |
      grep -Ev '^(SUBSYSTEM|KERNEL|ATTRS?\{[A-Za-z]+\}|ENV\{[A-Z_]+\})=="[^"]*"$|^(GROUP|MODE|ENV\{[A-Z_]+\})="[^"]*"$' || true)
[[ -z $bad ]] || fd_fail "$RULE: malformed: $bad"
fd_log "udev rule $vendor:$product → group dialout (usb device and tty)"
fd_log "PASS"
