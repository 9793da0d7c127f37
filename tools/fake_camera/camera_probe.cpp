// camera_probe: opens a camera through AravisCamera (the driver acquisition uses), grabs N frames and reports what
// came: one line per frame, the stream counters at the end, optionally the frames as PNG. For bench checks of a
// camera and for the integration tests. Exit 0 when every frame came, 1 when some did not, 2 on bad input.
#include <iostream>
#include <string>
#include <vector>

#include "camera/aravis_camera.hpp"
#include "config/deployment_file.hpp"
#include "io/atomic_output.hpp"
#include "program/standard_options.hpp"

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

int to_int(const std::string& option, const std::string& v) {
  try {
    std::size_t used = 0;
    const int n = std::stoi(v, &used);
    if (used == v.size()) return n;
  } catch (const std::exception&) {
  }
  throw InputError(std::string("camera_probe: ") + option + " needs an integer, got '" + v + "'");
}

double to_double(const std::string& option, const std::string& v) {
  try {
    std::size_t used = 0;
    const double d = std::stod(v, &used);
    if (used == v.size()) return d;
  } catch (const std::exception&) {
  }
  throw InputError(std::string("camera_probe: ") + option + " needs a number, got '" + v + "'");
}

ProbeOptions parse(const std::vector<std::string>& args) {
  ProbeOptions o;
  for (std::size_t i = 0; i + 1 < args.size(); ++i) {
    if (args[i] == "--config") {
      YamlSection root = load_deployment(args[i + 1]);
      YamlSection camera = root.section("camera", true);
      o.camera = CameraSettings::from_yaml(camera);
    }
  }
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--no-packet-resend") {
      o.camera.packet_resend = false;
      continue;
    }
    auto value = [&]() -> const std::string& {
      if (i + 1 >= args.size()) throw InputError("camera_probe: " + a + " needs a value");
      return args[++i];
    };
    if (a == "--config") {
      value();
    } else if (a == "--device") {
      o.camera.device = value();
    } else if (a == "--frames") {
      o.frames = to_int(a, value());
      if (o.frames < 1) throw InputError("camera_probe: --frames must be >= 1");
    } else if (a == "--trigger") {
      const std::string& t = value();
      if (t != "software" && t != "free_run") throw InputError("camera_probe: --trigger is software or free_run");
      o.camera.trigger = t == "software" ? TriggerMode::software : TriggerMode::free_run;
    } else if (a == "--frame-rate") {
      o.camera.frame_rate_hz = to_double(a, value());
    } else if (a == "--width") {
      o.camera.width = to_int(a, value());
    } else if (a == "--height") {
      o.camera.height = to_int(a, value());
    } else if (a == "--pixel-format") {
      o.camera.pixel_format = parse_pixel_encoding(value());
    } else if (a == "--exposure-us") {
      o.camera.exposure_us = to_double(a, value());
    } else if (a == "--timeout-ms") {
      o.camera.timeout_ms = to_int(a, value());
    } else if (a == "--packet-size") {
      o.camera.packet_size = to_int(a, value());
    } else if (a == "--out") {
      o.out_prefix = value();
    } else {
      throw InputError("camera_probe: unknown option '" + a + "'\n" + kUsage);
    }
  }
  if (o.camera.trigger == TriggerMode::free_run && !o.camera.frame_rate_hz) {
    throw InputError("camera_probe: --trigger free_run needs --frame-rate");
  }
  return o;
}

std::string numbered(const std::string& prefix, int i) {
  std::string n = std::to_string(i);
  return prefix + "_" + std::string(3 - std::min<std::size_t>(3, n.size()), '0') + n + ".png";
}

}  // namespace

int main(int argc, char** argv) {
  if (const auto code = answer_standard_option("camera_probe", argc, argv, kUsage)) return *code;
  try {
    const ProbeOptions o = parse(std::vector<std::string>(argv + 1, argv + argc));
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
  } catch (const Error& e) {
    std::cerr << e.what() << std::endl;
    return e.exit_status();
  } catch (const std::exception& e) {
    std::cerr << "camera_probe: " << e.what() << std::endl;
    return 1;
  }
}
