#!/usr/bin/env bash
# The REP 118 view: `focusdepth depth-image` republishes depth_fit's DepthMap as ROS 2 sensor_msgs/Image (32FC1,
# metres, NaN unknown) and CameraInfo, and a Cyclone DDS peer with types idlc made from idl/ros2_compat/ receives
# them on rt/focusdepth/depth/image and rt/focusdepth/depth/camera_info, as rviz or Foxglove would: the image is the
# map Fast DDS delivered to replay (size, NaN / +inf / finite cells, sum of metres), the camera model is the
# deployment's optics (fx = sensor distance / pixel pitch, scaled from the 640-px frame to the map's grid), and both
# carry the map's stamp.
source "$(dirname "$0")/lib.sh"
source "$(dirname "$0")/interop_lib.sh"
# The Cyclone peer joins without DDS Security (it is the third party without our certificates), so the pipeline it
# talks to runs unsecured too; the secured case is test_security_access.sh.
FD_SECURITY=off
fd_init "$@"
fd_interop_init
CLI=$FD_BUILD/tools/focusdepth/focusdepth
CONFIG=$FD_SOURCE/deploy/config/local.yaml
# Optics other than the defaults, so the camera model must come from the deployment.
fd_local_deployment "$FD_TMP/optics.yaml"
printf '\noptics:\n  sensor_distance_mm: 50.0\n  pixel_pitch_um: 6.0\n' >>"$FD_TMP/optics.yaml"

# Bad input: exit 2, one line naming what is wrong.
fd_expect_fail bad_maps "--maps" "$CLI" depth-image --maps x
fd_local_deployment "$FD_TMP/bad_optics.yaml"
printf '\noptics:\n  sensor_distance_mm: 10.0\n' >>"$FD_TMP/bad_optics.yaml"
fd_expect_fail bad_optics "bad_optics.yaml:[0-9]+: optics.sensor_distance_mm" \
  "$CLI" depth-image --config "$FD_TMP/bad_optics.yaml"

"$CLI" render "$FD_SOURCE/deploy/scenes/approaching_obstacle.yaml" -o "$FD_TMP/sweep" --plan depth_of_field \
  --frames 30 --time 0.8 >/dev/null || fd_fail "render failed"
fd_start peer "$PEER" --domain "$FOCUSDEPTH_DDS_DOMAIN" --naming depth-image
fd_wait_line "$FD_TMP/peer.out" "^ready" 10 >/dev/null || fd_fail "Cyclone peer did not start"
fd_start fm0 "$FD_BUILD/services/focus_measure/focus_measure" --config "$CONFIG" --worker-id 0
fd_start depth_fit "$FD_BUILD/services/depth_fit/depth_fit" --config "$CONFIG"
fd_start depth_image "$CLI" depth-image --config "$FD_TMP/optics.yaml" --frame-id test_camera --maps 1 --timeout 120
fd_wait_line "$FD_TMP/depth_image.err" "listening" 20 >/dev/null || fd_fail "depth-image did not start"
# The map is published once, to the readers matched then (volatile): both vendors must have matched both topics
# first. Cyclone learns of Fast DDS's endpoints up to a heartbeat period (~1 s) after the participant.
fd_wait_line "$FD_TMP/depth_image.err" "subscribers: image 1, camera_info 1" 20 >/dev/null \
  || fd_fail "depth-image: the Cyclone peer's readers did not match"
fd_wait_line "$FD_TMP/peer.out" "^matched image" 20 >/dev/null || fd_fail "Cyclone: Image writer not matched"
fd_wait_line "$FD_TMP/peer.out" "^matched camera_info" 20 >/dev/null || fd_fail "Cyclone: CameraInfo writer not matched"
mkdir -p "$FD_TMP/maps"
"$CLI" replay "$FD_TMP/sweep/sweep.yaml" --workers 1 --save-depth "$FD_TMP/maps" --require-complete \
  >"$FD_TMP/replay.out" 2>"$FD_TMP/replay.err" || { cat "$FD_TMP/replay.err" >&2; fd_fail "replay"; }
image=$(fd_wait_line "$FD_TMP/peer.out" "^image " 10) || fd_fail "Cyclone: no Image"
info=$(fd_wait_line "$FD_TMP/peer.out" "^camera_info " 10) || fd_fail "Cyclone: no CameraInfo"
fd_log "depth-image: $(cat "$FD_TMP/depth_image.out")"
fd_log "Cyclone: $image"
fd_log "Cyclone: $info"
fd_check_peer_map "$image" "$FD_TMP/maps/depth_1.tiff"
[[ $(fd_peer_field "$image" frame) == test_camera && $(fd_peer_field "$info" frame) == test_camera ]] \
  || fd_fail "frame_id is not --frame-id's"
[[ $(fd_peer_field "$image" stamp_ns) == "$(fd_peer_field "$info" stamp_ns)" ]] \
  || fd_fail "Image and CameraInfo stamps differ"
[[ $(fd_peer_field "$info" width) == "$(fd_peer_field "$image" width)" &&
   $(fd_peer_field "$info" height) == "$(fd_peer_field "$image" height)" ]] \
  || fd_fail "CameraInfo size is not the image's"
[[ $(fd_peer_field "$info" model) == plumb_bob ]] || fd_fail "distortion model $(fd_peer_field "$info" model)"
# fx = fy = 50 mm / (6 um x 640/W), cx = (W-1)/2, cy = (H-1)/2.
awk -v w="$(fd_peer_field "$image" width)" -v h="$(fd_peer_field "$image" height)" \
  -v fx="$(fd_peer_field "$info" fx)" -v fy="$(fd_peer_field "$info" fy)" \
  -v cx="$(fd_peer_field "$info" cx)" -v cy="$(fd_peer_field "$info" cy)" 'BEGIN {
    f = 50.0 / (6.0e-3 * 640 / w); d = fx - f; e = fy - f
    exit !(d * d < 1e-3 && e * e < 1e-3 && cx == (w - 1) / 2 && cy == (h - 1) / 2) }' \
  || fd_fail "camera model $info, want fx = fy = 50 mm / (6 um x 640 / width)"
fd_stop depth_image || fd_fail "depth-image did not exit cleanly"
fd_stop peer || fd_fail "Cyclone peer: bad samples or unclean exit: $(grep BAD "$FD_TMP/peer.out" | head -3)"
fd_stop depth_fit || fd_fail "depth_fit did not exit cleanly"
fd_stop fm0 || fd_fail "focus_measure did not exit cleanly"
fd_log "PASS"
