// An image file's bytes (a recorded sweep's frames, a scene's textures): decode_frame_gray, header checked first.
// The cap is lowered to 1024×1024 so that an over-large claim is cheap to find and a decode stays fast.
#include "fuzz_support.hpp"
#include "io/frame_io.hpp"
#include "io/image_header.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace focusdepth;
  (void)read_image_header({data, size});
  fuzz::refuse_or_accept([&] { (void)cv::sum(decode_frame_gray({data, size}, "frame.png", 1024 * 1024)); });
  return 0;
}
