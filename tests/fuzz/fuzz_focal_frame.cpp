// Frame bytes. First byte 0: a FocalFrame sample's CDR → decode_focal_frame, as every consumer of the topic does.
// Otherwise a camera buffer: encoding (1 byte), width and height (u32 LE each), then the pixels → decode_frame, which
// also covers the packed and Bayer encodings the camera side sees.
#include <focusdepth.h>

#include "camera/focal_frame_codec.hpp"
#include "camera/frame_decoder.hpp"
#include "fuzz_support.hpp"

namespace {

std::uint32_t le32(const std::uint8_t* p) {
  return p[0] | (std::uint32_t{p[1]} << 8) | (std::uint32_t{p[2]} << 16) | (std::uint32_t{p[3]} << 24);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace focusdepth;
  if (size < 1) return 0;
  if (data[0] == 0) {
    msg::FocalFrame frame;
    if (!fuzz::deserialize_sample(data + 1, size - 1, frame)) return 0;
    fuzz::refuse_or_accept([&] { (void)cv::sum(decode_focal_frame(frame)); });
    return 0;
  }
  if (size < 10) return 0;
  const auto encoding = static_cast<PixelEncoding>(data[1]);
  fuzz::refuse_or_accept([&] {
    const cv::Mat m = decode_frame(encoding, le32(data + 2), le32(data + 6), data + 10, size - 10);
    (void)cv::sum(m);
  });
  return 0;
}
