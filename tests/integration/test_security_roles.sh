#!/usr/bin/env bash
# focusdepth-pki's role table against the code: every role publishes exactly the topics its process makes writers
# for (make_writer<msg::X>, plus ServiceHealth where a HealthReporter runs) and subscribes exactly those it makes
# readers for; its topic list is topics.hpp's; governance protects each topic. A new reader in a service without
# its grant fails here, not as a refused reader at start-up. Needs no DDS.
set -euo pipefail
[[ $# -ge 2 ]] || { echo "usage: $0 BUILD_DIR SOURCE_DIR" >&2; exit 2; }
SRC=$(cd "$2" && pwd)
PKI=$SRC/deploy/security/focusdepth-pki
fail() { echo "[test_security_roles] FAIL: $*" >&2; exit 1; }

# The sources of each role's process (vehicle_gateway is another team's: no code here).
declare -A SOURCES=(
  [lens_control]="services/lens_control" [acquisition]="services/acquisition"
  [focus_measure_0]="services/focus_measure" [depth_fit]="services/depth_fit"
  [brake_monitor]="services/brake_monitor" [fake_camera]="tools/fake_camera/fake_camera_link.cpp"
  [frame_sink]="tools/fake_camera/frame_sink.cpp" [lens_command]="tools/lens_command/main.cpp"
  [record]="tools/focusdepth/dds_clients/dds_cmd_record.cpp tools/focusdepth/dds_clients/dds_cmd_record_mcap.cpp" [replay]="tools/focusdepth/dds_clients/dds_cmd_replay.cpp"
  [depth_maps]="tools/focusdepth/dds_clients/dds_cmd_depth_maps.cpp" [depth_image]="tools/focusdepth/dds_clients/dds_cmd_depth_image.cpp"
)
endpoints() {  # endpoints writer|reader PATH: the sorted topic names it makes
  local files
  files=$(find "${@:2}" -name '*.cpp' -o -name '*.hpp' | sort)
  {
    # shellcheck disable=SC2086
    grep -ohE "make_$1<msg::[A-Za-z]+>" $files | sed -E 's/.*<msg::([A-Za-z]+)>/\1/'
    # ROS 2's own messages (the REP 118 view) by their topics in topics.hpp's ros2_compat table.
    # shellcheck disable=SC2086
    grep -ohE "make_$1<ros::(Image|CameraInfo)_>" $files |
      sed -E 's|.*<ros::Image_>|rt/focusdepth/depth/image|; s|.*<ros::CameraInfo_>|rt/focusdepth/depth/camera_info|'
    if [[ $1 == writer ]] && grep -q "HealthReporter" $files; then echo ServiceHealth; fi
  } | sort -u | paste -sd, -
}
sorted() { tr ',' '\n' <<<"$1" | { grep -v '^$' || true; } | sort -u | paste -sd, -; }

checked=0
while read -r name pub sub; do
  pub=$(sorted "${pub#publish=}")
  sub=$(sorted "${sub#subscribe=}")
  [[ $name == vehicle_gateway ]] && { [[ $pub == VehicleState && -z $sub ]] || fail "vehicle_gateway: $pub / $sub"; continue; }
  [[ -n ${SOURCES[$name]:-} ]] || fail "role $name: no sources known to this test"
  # shellcheck disable=SC2086  # a role's sources may be several paths
  (cd "$SRC" && ls -d ${SOURCES[$name]} >/dev/null 2>&1) || fail "role $name: ${SOURCES[$name]} not found"
  # shellcheck disable=SC2086
  want_pub=$(cd "$SRC" && endpoints writer ${SOURCES[$name]})
  # shellcheck disable=SC2086
  want_sub=$(cd "$SRC" && endpoints reader ${SOURCES[$name]})
  [[ $pub == "$want_pub" ]] || fail "role $name publishes [$pub], its code writes [$want_pub]"
  [[ $sub == "$want_sub" ]] || fail "role $name subscribes [$sub], its code reads [$want_sub]"
  echo "[test_security_roles] $name: publish [$pub] subscribe [$sub]: as its code"
  checked=$((checked + 1))
done < <("$PKI" roles)
[[ $checked -eq ${#SOURCES[@]} ]] || fail "checked $checked roles, expected ${#SOURCES[@]}"

# The script's topic list is topics.hpp's, in wire names.
from_header=$(grep -oE '"focusdepth/[A-Za-z]+"' "$SRC/common/dds/topics.hpp" | tr -d '"' | sort | paste -sd, -)
from_script=$("$PKI" topics | sort | paste -sd, -)
[[ $from_header == "$from_script" ]] || fail "focusdepth-pki topics [$from_script] != topics.hpp [$from_header]"

# Governance: each topic has its own rule (ENCRYPT or SIGN), before the catch-all.
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
"$PKI" init "$dir/pki" 2>/dev/null
for t in $("$PKI" topics); do
  kind=$(grep -A6 "<topic_expression>$t</topic_expression>" "$dir/pki/governance.xml" |
         sed -nE 's/.*<data_protection_kind>([A-Z]+)<.*/\1/p')
  [[ $kind == ENCRYPT || $kind == SIGN ]] || fail "governance: $t has data protection '$kind'"
done
echo "[test_security_roles] topics and governance rules match topics.hpp ($(wc -w <<<"${from_header//,/ }") topics)"
