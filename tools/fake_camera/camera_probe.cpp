// camera_probe: opens a camera through AravisCamera (the driver acquisition uses), grabs N frames and reports what
// came: one line per frame, the stream counters at the end, optionally the frames as PNG. For bench checks of a
// camera and for the integration tests. Exit 0 when every frame came, 1 when some did not, 2 on bad input.
#include <iostream>
#include <string>
#include <vector>

#include "camera/aravis_camera.hpp"
#include "config/deployment_file.hpp"
#include "io/atomic_output.hpp"
#include "program/program_main.hpp"

using namespace focusdepth;

namespace {

struct ProbeOptions {
  CameraSettings camera;
  int frames = 1;
  std::string out_prefix;  // PREFIX_000.png, PREFIX_001.png, ...
};

const char* kUsage =
    "usage: camera_probe [--config DEPLOY.yaml] [--device ADDRESS|ID] [--frames N] [--trigger software|free_run]\n"
    "                    [--frame-rate HZ] [--width W --height H] [--pixel-format MONO8|...] [--exposure-us US]\n"
    "                    [--timeout-ms MS] [--packet-size BYTES] [--no-packet-resend] [--out PREFIX]\n";

const std::vector<OptionSpec> kOptions = {
    {"--config", true},      {"--device", true},     {"--frames", true},      {"--trigger", true},
    {"--frame-rate", true},  {"--width", true},      {"--height", true},      {"--pixel-format", true},
    {"--exposure-us", true}, {"--timeout-ms", true}, {"--packet-size", true}, {"--no-packet-resend", false},
    {"--out", true}};

ProbeOptions parse(const CommandLine& cl) {
  cl.expect_positional(0, "");
  ProbeOptions o;
  if (const auto config = cl.value("--config")) {  // the deployment's camera: first, the options override it
    YamlSection root = load_deployment(*config);
    YamlSection camera = root.section("camera", true);
    o.camera = CameraSettings::from_yaml(camera);
  }
  if (cl.flag("--no-packet-resend")) o.camera.packet_resend = false;
  o.camera.device = cl.value_or("--device", o.camera.device);
  o.frames = cl.int_value("--frames", o.frames, 1);
  if (cl.value("--trigger")) {
    o.camera.trigger = cl.choice("--trigger", {"software", "free_run"}, "") == "software" ? TriggerMode::software
                                                                                          : TriggerMode::free_run;
  }
  if (cl.value("--frame-rate")) o.camera.frame_rate_hz = cl.double_value("--frame-rate", 0, 0.1, 100000.0);
  if (cl.value("--width")) o.camera.width = cl.int_value("--width", 0, 1, 16384);
  if (cl.value("--height")) o.camera.height = cl.int_value("--height", 0, 1, 16384);
  if (const auto format = cl.value("--pixel-format")) o.camera.pixel_format = parse_pixel_encoding(*format);
  if (cl.value("--exposure-us")) o.camera.exposure_us = cl.double_value("--exposure-us", 0, 1.0, 10.0e6);
  if (cl.value("--timeout-ms")) o.camera.timeout_ms = cl.int_value("--timeout-ms", 0, 1, 60000);
  if (cl.value("--packet-size")) o.camera.packet_size = cl.int_value("--packet-size", 0, 576, 16384);
  o.out_prefix = cl.value_or("--out", "");
  if (o.camera.trigger == TriggerMode::free_run && !o.camera.frame_rate_hz) {
    throw UsageError("--trigger free_run needs --frame-rate");
  }
  return o;
}

std::string numbered(const std::string& prefix, int i) {
  std::string n = std::to_string(i);
  return prefix + "_" + std::string(3 - std::min<std::size_t>(3, n.size()), '0') + n + ".png";
}

}  // namespace

int main(int argc, char** argv) {
  return run_program("camera_probe", argc, argv, kUsage, kOptions, [](const CommandLine& cl) {
    const ProbeOptions o = parse(cl);
    AravisCamera camera(o.camera);
    const CameraInfo info = camera.info();
    std::cout << "camera vendor=" << info.vendor << " model=" << info.model << " serial=" << info.serial
              << " id=" << info.device_id << " sensor=" << info.sensor_width << "x" << info.sensor_height
              << " region=" << info.width << "x" << info.height << " format=" << info.pixel_format
              << " trigger=" << info.trigger;
    if (info.gige) std::cout << " packet_size=" << info.packet_size << " packet_resend=" << info.packet_resend;
    std::cout << std::endl;
    camera.start();
    int received = 0;
    for (int i = 0; i < o.frames; ++i) {
      if (o.camera.trigger == TriggerMode::software) camera.software_trigger();
      const auto frame = camera.grab();
      if (!frame) {
        std::cout << "frame " << i << " timeout" << std::endl;
        continue;
      }
      ++received;
      const cv::Mat image = frame->image();
      std::cout << "frame " << i << " id=" << frame->frame_id << " camera_ns=" << frame->camera_timestamp_ns
                << " system_ns=" << frame->system_timestamp_ns << " size=" << frame->width << "x" << frame->height
                << " bytes=" << frame->pixels.size() << " mean=" << cv::mean(image)[0]
                << " dropped_before=" << frame->dropped_before << std::endl;
      if (!o.out_prefix.empty()) write_image_atomically(numbered(o.out_prefix, i), image);
    }
    camera.stop();
    const StreamCounters c = camera.counters();
    std::cout << "counters completed=" << c.completed << " failures=" << c.failures << " underruns=" << c.underruns
              << " resent=" << c.resent_packets << " missing_packets=" << c.missing_packets
              << " resend_requests=" << c.resend_requests << " grabbed=" << c.grabbed << " timeouts=" << c.timeouts
              << " incomplete=" << c.incomplete << " flushed=" << c.flushed << " dropped=" << c.dropped
              << " out_of_order=" << c.out_of_order << " malformed=" << c.malformed << std::endl;
    std::cout << "stream_info";
    for (const auto& [name, value] : c.stream_info) std::cout << " " << name << "=" << value;
    std::cout << std::endl;
    return received == o.frames ? 0 : 1;
  });
}
