// fuzz_make_seeds CORPUS_DIR: writes the generated part of the seed corpora (serialized samples, a SWEEP.yaml as
// SweepManifest::save writes it) into CORPUS_DIR/NAME/. Run it after an IDL change and commit what it wrote:
//   build/fuzz/tests/fuzz/fuzz_make_seeds tests/fuzz/corpus
#include <focusdepth.h>
#include <focusdepthPubSubTypes.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "camera/focal_frame_codec.hpp"
#include "camera/frame_decoder.hpp"
#include "io/sweep_manifest.hpp"

namespace {

using namespace focusdepth;
using Bytes = std::vector<std::uint8_t>;
namespace fs = std::filesystem;

template <class PubSubType, class Sample>
Bytes cdr(Sample sample) {
  PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&sample)());
  if (!type.serialize(&sample, &payload)) throw std::runtime_error("serialize failed");
  return Bytes(payload.data, payload.data + payload.length);
}

void write(const fs::path& path, const Bytes& bytes) {
  fs::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()),
                                              static_cast<std::streamsize>(bytes.size()));
}

Bytes prefixed(std::uint8_t first, const Bytes& rest) {
  Bytes out{first};
  out.insert(out.end(), rest.begin(), rest.end());
  return out;
}

void record(Bytes& out, std::uint8_t kind, const Bytes& body) {
  out.push_back(kind);
  out.push_back(static_cast<std::uint8_t>(body.size() & 0xFF));
  out.push_back(static_cast<std::uint8_t>(body.size() >> 8));
  out.insert(out.end(), body.begin(), body.end());
}

msg::FocalFrame frame(const cv::Mat& image, std::uint32_t plane) {
  msg::FocalFrame f;
  f.sweep_id(1);
  f.plane_index(plane);
  f.stamp_ns(1797142200000000000ull);
  f.focus_distance_m(1.0);
  set_focal_frame_pixels(f, image);
  return f;
}

cv::Mat texture(int w, int h, int type) {
  cv::Mat m(h, w, CV_32F);
  cv::randu(m, 0.0, 1.0);
  cv::Mat out;
  const double scale = type == CV_8U ? 255.0 : type == CV_16U ? 65535.0 : 1.0;
  m.convertTo(out, type, scale);
  return out;
}

msg::SweepInfo sweep_info(std::uint32_t id, int planes) {
  msg::SweepInfo s;
  s.sweep_id(id);
  s.plane_count(static_cast<std::uint32_t>(planes));
  s.width(16);
  s.height(12);
  for (int i = 0; i < planes; ++i) s.distance_m().push_back(0.5 + 0.25 * i);
  return s;
}

msg::FocusMeasure measure(std::uint32_t id, int plane, int peak) {
  msg::FocusMeasure m;
  m.sweep_id(id);
  m.plane_index(static_cast<std::uint32_t>(plane));
  m.width(8);
  m.height(6);
  m.stride(2);
  m.frame_stamp_ns(1797142200000000000ull + plane);
  for (int i = 0; i < 48; ++i) m.values().push_back(1.0f / (1.0f + static_cast<float>((plane - peak) * (plane - peak))) + 0.01f * i);
  return m;
}

msg::LensState lens_state(std::uint32_t sweep, std::uint32_t plane, bool triangle) {
  msg::LensState s;
  s.sweep_id(sweep);
  s.plane_index(plane);
  s.status(msg::LENS_OK);
  s.settled(true);
  s.target_power_dpt(2.0);
  s.applied_power_dpt(2.0);
  s.stamp_ns(1797142200000000000ull);
  if (triangle) {
    s.drive(msg::LENS_DRIVE_TRIANGLE);
    s.wave_origin_ns(1797142200000000000ull);
    s.low_dpt(0.2);
    s.high_dpt(2.0);
    s.period_s(0.4);
  }
  return s;
}

msg::DepthMap depth_map(std::uint32_t id, float obstacle_m) {
  msg::DepthMap m;
  m.sweep_id(id);
  m.stamp_ns(1797142200000000000ull);
  m.width(8);
  m.height(6);
  m.metric(true);
  m.complete(true);
  m.frames_used(10);
  m.frames_expected(10);
  m.latency_s(0.1);
  m.method("heisenberg");
  for (int i = 0; i < 48; ++i) {
    const float d = i % 7 == 0 ? std::numeric_limits<float>::quiet_NaN()
                    : i % 3 == 0 ? std::numeric_limits<float>::infinity() : obstacle_m;
    m.depth().push_back(d);
    m.confidence().push_back(0.5f);
  }
  m.coverage(0.5);
  return m;
}

msg::VehicleState vehicle(double speed) {
  msg::VehicleState v;
  v.stamp_ns(1797142200000000000ull);
  v.speed_mps(speed);
  return v;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: fuzz_make_seeds CORPUS_DIR\n");
    return 2;
  }
  const fs::path dir = argv[1];
  cv::setRNGSeed(7);

  // SWEEP.yaml as a render or a recording writes it.
  SweepManifest sweep;
  for (int i = 1; i <= 5; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%03d.png", i);
    sweep.frames.push_back({name, i, 0.5 + 0.25 * i, 1797142200000000000ll + 5100000ll * i});
  }
  sweep.optics = OpticsParams{};
  fs::create_directories(dir / "sweep_manifest");
  sweep.save((dir / "sweep_manifest" / "rendered.yaml").string());

  // FocalFrames (CDR) for the decoders and the focus worker.
  const std::vector<std::pair<std::string, cv::Mat>> images{
      {"mono8", texture(32, 24, CV_8U)}, {"mono16", texture(32, 24, CV_16U)}, {"mono32f", texture(16, 12, CV_32F)}};
  for (const auto& [name, image] : images) {
    const Bytes sample = cdr<msg::FocalFramePubSubType>(frame(image, 1));
    write(dir / "focal_frame" / ("cdr_" + name), prefixed(0, sample));
    write(dir / "focus_measure_frame" / ("vwc_" + name), prefixed(0, sample));
    write(dir / "focus_measure_frame" / ("lapm_" + name), prefixed(2, sample));
  }
  // Camera buffers: encoding, width, height (u32 LE), pixels. Packed 10-bit and Bayer, 8×4.
  auto camera_buffer = [](std::uint8_t encoding, std::uint32_t w, std::uint32_t h, std::size_t bytes) {
    Bytes b{1, encoding};
    for (std::uint32_t v : {w, h})
      for (int i = 0; i < 4; ++i) b.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
    for (std::size_t i = 0; i < bytes; ++i) b.push_back(static_cast<std::uint8_t>(i * 37));
    return b;
  };
  for (int e = 0; e <= static_cast<int>(PixelEncoding::mono32f) + 8; ++e) {
    const auto enc = static_cast<PixelEncoding>(e);
    try {
      write(dir / "focal_frame" / ("camera_" + std::to_string(e)),
            camera_buffer(static_cast<std::uint8_t>(e), 8, 4, frame_size_bytes(enc, 8, 4)));
    } catch (const InputError&) {
      // not an encoding: no seed
    }
  }

  // depth_fit: a sweep in order; one out of order with its SweepInfo last; one with a plane missing, timed out.
  Bytes in_order, reversed, missing;
  record(in_order, 0, cdr<msg::SweepInfoPubSubType>(sweep_info(1, 6)));
  for (int p = 1; p <= 6; ++p) record(in_order, 1, cdr<msg::FocusMeasurePubSubType>(measure(1, p, 3)));
  for (int p = 6; p >= 1; --p) record(reversed, 1, cdr<msg::FocusMeasurePubSubType>(measure(2, p, 4)));
  record(reversed, 0, cdr<msg::SweepInfoPubSubType>(sweep_info(2, 6)));
  record(missing, 0, cdr<msg::SweepInfoPubSubType>(sweep_info(3, 6)));
  for (int p = 2; p <= 6; ++p) record(missing, 1, cdr<msg::FocusMeasurePubSubType>(measure(3, p, 2)));
  record(missing, 2, Bytes{60});
  write(dir / "depth_fit_samples" / "in_order", in_order);
  write(dir / "depth_fit_samples" / "reversed", reversed);
  write(dir / "depth_fit_samples" / "missing_plane", missing);

  // acquisition: the stepped sweep's three planes answered; a triangle confirmed, then a pause and a reconfirm.
  Bytes stepped, triangle;
  for (std::uint32_t p = 1; p <= 3; ++p) {
    record(stepped, 0, cdr<msg::LensStatePubSubType>(lens_state(1, p, false)));
    record(stepped, 1, Bytes{1});
  }
  record(triangle, 0, cdr<msg::LensStatePubSubType>(lens_state(1, 0, true)));
  record(triangle, 2, Bytes{0});
  record(triangle, 2, Bytes{1});
  record(triangle, 1, Bytes{10});
  record(triangle, 0, cdr<msg::LensStatePubSubType>(lens_state(2, 0, true)));
  // brake_monitor: the sweep's plan, the vehicle moving, a free map, an obstacle close (BRAKE), a blind map, time.
  Bytes drive;
  record(drive, 2, cdr<msg::SweepInfoPubSubType>(sweep_info(1, 10)));
  record(drive, 1, cdr<msg::VehicleStatePubSubType>(vehicle(3.0)));
  record(drive, 0, cdr<msg::DepthMapPubSubType>(depth_map(1, 9.0f)));
  record(drive, 0, cdr<msg::DepthMapPubSubType>(depth_map(2, 1.5f)));
  record(drive, 0, cdr<msg::DepthMapPubSubType>(depth_map(3, std::numeric_limits<float>::quiet_NaN())));
  record(drive, 3, Bytes{60});
  record(drive, 4, Bytes{1});
  write(dir / "brake_monitor_samples" / "drive", drive);
  write(dir / "acquisition_lens_state" / "stepped", stepped);
  write(dir / "acquisition_lens_state" / "triangle", triangle);
  return 0;
}
