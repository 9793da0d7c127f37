// decode_frame on a 640x480 frame, per encoding: what every FocalFrame consumer pays before its focus measure.
#include <benchmark/benchmark.h>

#include <opencv2/core.hpp>
#include <vector>

#include "camera/frame_decoder.hpp"

namespace focusdepth {
namespace {

constexpr std::uint32_t kW = 640, kH = 480;

std::vector<std::uint8_t> random_bytes(PixelEncoding e) {
  std::vector<std::uint8_t> bytes(frame_size_bytes(e, kW, kH));
  cv::Mat m(1, static_cast<int>(bytes.size()), CV_8UC1, bytes.data());
  cv::randu(m, 0, 256);
  if (e == PixelEncoding::mono12) {  // keep the samples within 12 bits
    for (std::size_t i = 1; i < bytes.size(); i += 2) bytes[i] &= 0x0f;
  }
  return bytes;
}

void BM_DecodeFrame(benchmark::State& state, PixelEncoding e) {
  const std::vector<std::uint8_t> bytes = random_bytes(e);
  for (auto _ : state) {
    cv::Mat m = decode_frame(e, kW, kH, bytes.data(), bytes.size());
    benchmark::DoNotOptimize(m.data);
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * bytes.size()));
}

BENCHMARK_CAPTURE(BM_DecodeFrame, mono8_view, PixelEncoding::mono8);
BENCHMARK_CAPTURE(BM_DecodeFrame, mono12_bit_check, PixelEncoding::mono12);
BENCHMARK_CAPTURE(BM_DecodeFrame, mono16_view, PixelEncoding::mono16);
BENCHMARK_CAPTURE(BM_DecodeFrame, mono10p_unpack, PixelEncoding::mono10p);
BENCHMARK_CAPTURE(BM_DecodeFrame, mono12_packed_unpack, PixelEncoding::mono12_packed);
BENCHMARK_CAPTURE(BM_DecodeFrame, bayer_rg8_luminance, PixelEncoding::bayer_rg8);

}  // namespace
}  // namespace focusdepth
