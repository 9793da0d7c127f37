// focusdepth camera --id ID info | grab N -o DIR: check a GigE Vision / USB3 Vision camera through the driver
// acquisition uses (AravisCamera), and record frames as a sweep folder the offline tools read.
#include <arv.h>

#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "camera/aravis_camera.hpp"
#include "focusdepth/command.hpp"
#include "program/command_line.hpp"
#include "io/atomic_output.hpp"
#include "io/sweep_manifest.hpp"

namespace focusdepth {
namespace {

const char* const kUsage =
    "usage: focusdepth camera --id ID [options] info | grab N -o DIR\n"
    "Opens an Aravis camera (GigE Vision or USB3 Vision) and applies the options, then:\n"
    "  info        vendor, model, serial, the features in use (region, format, exposure, gain, rate, trigger)\n"
    "              and the pixel formats the camera offers (those focusdepth decodes marked *)\n"
    "  grab N      N >= 3 frames (one per software trigger, or free-running) written to DIR as frame_001.png ...\n"
    "              (8-bit, or 16-bit for MONO10/12/16) with DIR/sweep.yaml (no focus distances: no lens moved);\n"
    "              prints each frame's id and timestamps and the stream counters. DIR appears whole or not at all.\n\n"
    "options:\n"
    "  --id ID                  an IP address (opened directly, no discovery broadcast), an Aravis device id or\n"
    "                           serial:XXXX (discovery, the camera with that serial number)\n"
    "  -o DIR                   output folder for grab\n"
    "  --pixel-format F         MONO8 (default) | MONO10 | MONO12 | MONO16 | ..._PACKED | BAYER_RG8 | ...\n"
    "  --width W --height H     region size (default 640x480), in binned pixels\n"
    "  --offset-x X --offset-y Y  region origin on the sensor (default 0,0)\n"
    "  --binning-x B --binning-y B  sensor pixels per image pixel, 1..16 (default 1)\n"
    "  --exposure-us US         exposure time (default 1000)\n"
    "  --gain-db DB             gain (default 0)\n"
    "  --frame-rate HZ          acquisition frame rate (needed for free_run)\n"
    "  --trigger T              software (default) | free_run | hardware (an input line fires each frame)\n"
    "  --trigger-source LINE    hardware: the GenICam TriggerSource (default Line0)\n"
    "  --trigger-activation E   hardware: rising | falling (default: the camera's)\n"
    "  --timeout-ms MS          a frame not here in this time is an error (default 1000)\n";

CameraSettings settings_from(const CommandLine& cl) {
  CameraSettings s;
  s.device = cl.required("--id");
  if (const auto f = cl.value("--pixel-format")) s.pixel_format = parse_pixel_encoding(*f);
  s.width = cl.int_value("--width", s.width, 1, 65535);
  s.height = cl.int_value("--height", s.height, 1, 65535);
  s.offset_x = cl.int_value("--offset-x", s.offset_x, 0, 65535);
  s.offset_y = cl.int_value("--offset-y", s.offset_y, 0, 65535);
  s.binning_x = cl.int_value("--binning-x", s.binning_x, 1, 16);
  s.binning_y = cl.int_value("--binning-y", s.binning_y, 1, 16);
  s.exposure_us = cl.double_value("--exposure-us", s.exposure_us, 1.0, 1e7);
  s.gain_db = cl.double_value("--gain-db", s.gain_db, -100.0, 100.0);
  if (cl.value("--frame-rate")) s.frame_rate_hz = cl.double_value("--frame-rate", 0.0, 0.01, 1e6);
  const std::string trigger = cl.choice("--trigger", {"software", "free_run", "hardware"}, "software");
  s.trigger = trigger == "software" ? TriggerMode::software
              : trigger == "free_run" ? TriggerMode::free_run
                                      : TriggerMode::hardware;
  if (s.trigger != TriggerMode::hardware && (cl.value("--trigger-source") || cl.value("--trigger-activation"))) {
    throw UsageError("--trigger-source and --trigger-activation need --trigger hardware");
  }
  if (const auto src = cl.value("--trigger-source")) s.trigger_source = *src;
  if (cl.value("--trigger-activation")) {
    s.trigger_rising_edge = cl.choice("--trigger-activation", {"rising", "falling"}, "rising") == "rising";
  }
  if (s.trigger == TriggerMode::free_run && !s.frame_rate_hz) throw UsageError("--trigger free_run needs --frame-rate");
  s.timeout_ms = cl.int_value("--timeout-ms", s.timeout_ms, 1, 600000);
  return s;
}

// What the camera offers, asked before AravisCamera takes it (a GigE camera has one controlling host at a time).
std::vector<std::string> offered_pixel_formats(const std::string& id) {
  GError* error = nullptr;
  ArvCamera* camera = arv_camera_new(id.c_str(), &error);
  std::vector<std::string> out;
  if (camera) {
    guint n = 0;
    const char** names = arv_camera_dup_available_pixel_formats_as_strings(camera, &n, &error);
    for (guint i = 0; names && i < n; ++i) out.emplace_back(names[i]);
    g_free(names);
    g_object_unref(camera);
  }
  // No list is not fatal here: opening the camera right after says what is wrong with it.
  g_clear_error(&error);
  return out;
}

bool decodable(const std::string& genicam) {
  for (const PixelEncoding e : all_pixel_encodings())
    if (is_camera_format(e) && genicam_pixel_format(e) == genicam) return true;
  return false;
}

void print_counters(const StreamCounters& c) {
  std::printf(
      "counters completed=%llu failures=%llu underruns=%llu resent=%llu missing=%llu grabbed=%llu "
      "timeouts=%llu incomplete=%llu dropped=%llu malformed=%llu\n",
      static_cast<unsigned long long>(c.completed), static_cast<unsigned long long>(c.failures),
      static_cast<unsigned long long>(c.underruns), static_cast<unsigned long long>(c.resent_packets),
      static_cast<unsigned long long>(c.missing_packets), static_cast<unsigned long long>(c.grabbed),
      static_cast<unsigned long long>(c.timeouts), static_cast<unsigned long long>(c.incomplete),
      static_cast<unsigned long long>(c.dropped), static_cast<unsigned long long>(c.malformed));
}

int run_info(const CameraSettings& s) {
  const std::vector<std::string> formats = offered_pixel_formats(s.device);
  const AravisCamera camera(s);
  const CameraInfo i = camera.info();
  std::printf("camera %s\n", s.device.c_str());
  std::printf("  vendor        %s\n  model         %s\n  serial        %s\n  device id     %s\n", i.vendor.c_str(),
              i.model.c_str(), i.serial.c_str(), i.device_id.c_str());
  std::printf("  sensor        %dx%d\n  region        %dx%d at (%d,%d)\n  binning       %dx%d\n  pixel format  %s\n",
              i.sensor_width, i.sensor_height, i.width, i.height, i.offset_x, i.offset_y, i.binning_x, i.binning_y,
              i.pixel_format.c_str());
  std::printf("  exposure      %.1f us\n  gain          %.1f dB (requested)\n  frame rate    %.2f Hz\n", i.exposure_us,
              s.gain_db, i.frame_rate_hz);
  std::printf("  trigger       %s", i.trigger.c_str());
  if (!i.trigger_source.empty()) std::printf(" (source %s)", i.trigger_source.c_str());
  if (!i.trigger_activation.empty()) std::printf(" (activation %s)", i.trigger_activation.c_str());
  std::printf("\n  formats      ");
  for (const auto& f : formats) std::printf(" %s%s", f.c_str(), decodable(f) ? "*" : "");
  std::printf("%s\n", formats.empty() ? " (the camera lists none)" : "");
  return 0;
}

int run_grab(const CameraSettings& s, int count, const std::string& out_dir) {
  AtomicOutputDir out(out_dir);
  AravisCamera camera(s);
  const CameraInfo i = camera.info();
  std::printf("camera %s: %s %s serial %s, %dx%d %s, trigger %s\n", s.device.c_str(), i.vendor.c_str(),
              i.model.c_str(), i.serial.c_str(), i.width, i.height, i.pixel_format.c_str(), i.trigger.c_str());
  SweepManifest manifest;
  camera.start();
  for (int n = 1; n <= count; ++n) {
    if (s.trigger == TriggerMode::software) camera.software_trigger();
    const auto frame = camera.grab();
    if (!frame) {
      print_counters(camera.counters());
      throw CameraError("camera " + s.device + ": frame " + std::to_string(n) + " of " + std::to_string(count) +
                        " did not come within " + std::to_string(s.timeout_ms) + " ms; nothing written");
    }
    char name[32];
    std::snprintf(name, sizeof name, "frame_%03d.png", n);
    out.write_image(name, frame->image());
    manifest.frames.push_back({name, n, std::nullopt});
    std::printf("frame %d id=%llu camera_ns=%llu system_ns=%llu dropped_before=%llu -> %s\n", n,
                static_cast<unsigned long long>(frame->frame_id),
                static_cast<unsigned long long>(frame->camera_timestamp_ns),
                static_cast<unsigned long long>(frame->system_timestamp_ns),
                static_cast<unsigned long long>(frame->dropped_before), name);
  }
  camera.stop();
  print_counters(camera.counters());
  manifest.save(out.staged_path("sweep.yaml"));
  out.commit();
  std::printf("wrote %s/{frame_*.png, sweep.yaml}\n", out.dir().c_str());
  return 0;
}

int run(const std::vector<std::string>& args) {
  const CommandLine cl(args, {{"--id", true},
                              {"-o", true},
                              {"--pixel-format", true},
                              {"--width", true},
                              {"--height", true},
                              {"--offset-x", true},
                              {"--offset-y", true},
                              {"--binning-x", true},
                              {"--binning-y", true},
                              {"--exposure-us", true},
                              {"--gain-db", true},
                              {"--frame-rate", true},
                              {"--trigger", true},
                              {"--trigger-source", true},
                              {"--trigger-activation", true},
                              {"--timeout-ms", true}});
  const auto& p = cl.positional();
  if (p.empty()) throw UsageError("missing action: info or grab N");
  if (p[0] == "info") {
    cl.expect_positional(1, "info");
    return run_info(settings_from(cl));
  }
  if (p[0] == "grab") {
    cl.expect_positional(2, "grab N");
    std::size_t used = 0;
    int count = 0;
    try {
      count = std::stoi(p[1], &used);
    } catch (const std::exception&) {
      used = 0;
    }
    // sweep.yaml describes a sweep: at least three frames (SweepManifest's rule).
    if (used != p[1].size() || count < 3 || count > 100000)
      throw UsageError("grab N: '" + p[1] + "' is not a number of frames in 3..100000");
    const std::string out_dir = cl.required("-o");
    return run_grab(settings_from(cl), count, out_dir);
  }
  throw UsageError("unknown action '" + p[0] + "' (info, grab)");
}

const RegisterCommand kRegister{
    {"camera", "check a GigE/USB3 Vision camera (info) and record frames with a sweep.yaml (grab)", kUsage, run}};

}  // namespace
}  // namespace focusdepth
