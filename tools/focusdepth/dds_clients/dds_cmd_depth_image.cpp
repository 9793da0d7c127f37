// focusdepth depth-image: the REP 118 view of depth_fit's DepthMaps. Each metric map is republished as a ROS 2
// sensor_msgs/Image (32FC1, metres, NaN unknown, +inf beyond the sweep) with its sensor_msgs/CameraInfo (a pinhole
// at the sensor distance of the deployment's optics, scaled to the map's grid), on rt/focusdepth/depth/image and
// rt/focusdepth/depth/camera_info, so rviz and Foxglove depth displays show them. Types: idl/ros2_compat/.
#include <bit>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <optional>
#include <string>

#include <focusdepth.h>
#include <sensor_msgs.h>

#include "focusdepth/command.hpp"
#include "program/command_line.hpp"
#include "config/deployment_file.hpp"
#include "dds/participant.hpp"
#include "dds/ros2_compat_traits.hpp"
#include "focusdepth/dds_clients/dds_command_settings.hpp"
#include "optics/optics_params.hpp"
#include "program/log.hpp"
#include "program/stop_signal.hpp"

namespace focusdepth {
namespace {

namespace ros = sensor_msgs::msg::dds_;

const char* const kUsage =
    "usage: focusdepth depth-image [--config DEPLOYMENT.yaml] [--frame-id ID] [--maps N] [--timeout S]\n"
    "Republishes every metric DepthMap as a ROS 2 sensor_msgs/Image (32FC1, metres, NaN unknown, +inf beyond the\n"
    "sweep; REP 118) on rt/focusdepth/depth/image and its sensor_msgs/CameraInfo on rt/focusdepth/depth/camera_info\n"
    "(pinhole: the optics' sensor distance over the pixel pitch, scaled from the sweep's frame to the map's grid;\n"
    "header.frame_id ID, default focusdepth_camera). One line per map. Ends after N maps (exit 0), after S seconds\n"
    "without them all (exit 1), or on SIGINT/SIGTERM (exit 0). A map in plane units or of the wrong size is skipped\n"
    "with a message. Logs the number of subscribers of each topic when it changes.\n";

std_msgs::msg::dds_::Header_ header(std::uint64_t stamp_ns, const std::string& frame_id) {
  std_msgs::msg::dds_::Header_ h;
  h.stamp().sec(static_cast<std::int32_t>(stamp_ns / 1'000'000'000u));
  h.stamp().nanosec(static_cast<std::uint32_t>(stamp_ns % 1'000'000'000u));
  h.frame_id(frame_id);
  return h;
}

// The map's floats as they are in memory, with the host's byte order declared.
ros::Image_ depth_image(const msg::DepthMap& m, const std::string& frame_id) {
  ros::Image_ img;
  img.header(header(m.stamp_ns(), frame_id));
  img.height(m.height());
  img.width(m.width());
  img.encoding("32FC1");
  img.is_bigendian(std::endian::native == std::endian::big ? 1 : 0);
  img.step(m.width() * static_cast<std::uint32_t>(sizeof(float)));
  img.data().resize(m.depth().size() * sizeof(float));
  std::memcpy(img.data().data(), m.depth().data(), img.data().size());
  return img;
}

// A pinhole whose principal distance is the sensor distance D1, in map cells of `scale` sensor pixels.
double focal_px(const OpticsParams& optics, double scale) {
  return optics.sensor_distance_mm / (optics.pixel_pitch_um * 1e-3 * scale);
}

ros::CameraInfo_ camera_info(const msg::DepthMap& m, const OpticsParams& optics, double scale,
                             const std::string& frame_id) {
  ros::CameraInfo_ info;
  info.header(header(m.stamp_ns(), frame_id));
  info.height(m.height());
  info.width(m.width());
  info.distortion_model("plumb_bob");
  info.d({0, 0, 0, 0, 0});
  const double f = focal_px(optics, scale);
  const double cx = (m.width() - 1) / 2.0, cy = (m.height() - 1) / 2.0;
  info.k({f, 0, cx, 0, f, cy, 0, 0, 1});
  info.r({1, 0, 0, 0, 1, 0, 0, 0, 1});
  info.p({f, 0, cx, 0, 0, f, cy, 0, 0, 0, 1, 0});
  return info;
}

// Why a map cannot be shown as a REP 118 depth image, or nullptr if it can.
const char* skip_reason(const msg::DepthMap& m, std::uint32_t frame_width) {
  if (!m.metric()) return "in plane units, not metres";
  if (m.width() == 0 || m.depth().size() != std::size_t{m.width()} * m.height()) return "of wrong size";
  if (frame_width == 0) return "before any SweepInfo (no frame size for the camera model)";
  return nullptr;
}

OpticsParams deployment_optics(const std::optional<std::string>& config) {
  if (!config) return OpticsParams{};
  YamlSection root = load_deployment(*config);
  if (!root.has("optics")) return OpticsParams{};
  YamlSection optics = root.section("optics");
  return OpticsParams::from_yaml(optics);
}

int run(const std::vector<std::string>& args) {
  const CommandLine cl(args, {{"--config", true}, {"--frame-id", true}, {"--maps", true}, {"--timeout", true}});
  cl.expect_positional(0, "");
  const std::string frame_id = cl.value("--frame-id").value_or("focusdepth_camera");
  const int target = cl.int_value("--maps", 0, 0, 1'000'000);
  const double timeout_s = cl.double_value("--timeout", 0, 0, 1e6);  // 0: none
  const OpticsParams optics = deployment_optics(cl.value("--config"));
  DdsParticipant participant(command_dds_settings(cl.value("--config")), "depth_image");
  auto image_writer = participant.make_writer<ros::Image_>();
  auto info_writer = participant.make_writer<ros::CameraInfo_>();
  std::mutex mutex;
  std::condition_variable cv;
  int published = 0;
  std::uint32_t frame_width = 0;  // of the latest sweep: the map's grid is this / map width sensor pixels a cell
  auto sweep_reader = participant.make_reader<msg::SweepInfo>([&](const msg::SweepInfo& s) {
    std::lock_guard lock(mutex);
    frame_width = s.width();
  });
  auto map_reader = participant.make_reader<msg::DepthMap>([&](const msg::DepthMap& m) {
    std::lock_guard lock(mutex);
    const char* skip = skip_reason(m, frame_width);
    if (skip != nullptr) {
      log_printf(LogLevel::warn, "focusdepth depth-image: sweep %u: DepthMap %s: skipped", m.sweep_id(), skip);
      return;
    }
    const double scale = static_cast<double>(frame_width) / m.width();
    const bool ok = image_writer->publish(depth_image(m, frame_id)) &&
                    info_writer->publish(camera_info(m, optics, scale, frame_id));
    if (!ok) {
      log_printf(
          LogLevel::error, "focusdepth depth-image: sweep %u: %s", m.sweep_id(),
          !image_writer->last_error().empty() ? image_writer->last_error().c_str() : info_writer->last_error().c_str());
      return;
    }
    std::printf("image sweep=%u width=%u height=%u encoding=32FC1 fx=%.3f frame=%s\n", m.sweep_id(), m.width(),
                m.height(), focal_px(optics, scale), frame_id.c_str());
    std::fflush(stdout);
    ++published;
    cv.notify_all();
  });
  stop_on_signals();
  log_printf(LogLevel::info, "focusdepth depth-image: listening");
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  std::unique_lock lock(mutex);
  int image_subscribers = 0, info_subscribers = 0;
  while (!stop_requested() && (target == 0 || published < target)) {
    cv.wait_for(lock, std::chrono::milliseconds(50));
    // Who is watching: a viewer that joins after a map was published sees the next one, not that one (volatile).
    if (image_writer->matched() != image_subscribers || info_writer->matched() != info_subscribers) {
      image_subscribers = image_writer->matched();
      info_subscribers = info_writer->matched();
      log_printf(LogLevel::info, "focusdepth depth-image: subscribers: image %d, camera_info %d", image_subscribers,
                 info_subscribers);
    }
    if (timeout_s > 0 && std::chrono::steady_clock::now() >= until) {
      log_printf(LogLevel::error, "focusdepth depth-image: %d of %d maps within %.1f s", published, target, timeout_s);
      return 1;
    }
  }
  lock.unlock();
  // The last samples reach the readers before the writers go (reliable: acknowledged or given up after 2 s).
  image_writer->wait_for_acknowledgments(std::chrono::seconds(2));
  info_writer->wait_for_acknowledgments(std::chrono::seconds(2));
  return 0;
}

const RegisterCommand kRegister{
    {"depth-image", "republish DepthMaps as ROS 2 sensor_msgs/Image + CameraInfo (REP 118)", kUsage, run}};

}  // namespace
}  // namespace focusdepth
