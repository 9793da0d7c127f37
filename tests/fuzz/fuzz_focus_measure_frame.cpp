// focus_measure's input: a FocalFrame sample's CDR → decode_focal_frame → FocusWorkerCore::process, the worker's
// path from DDS to its measure. The first byte picks the measure (VWC at stride 2 and 1, a classic operator).
#include <focusdepth.h>

#include "camera/focal_frame_codec.hpp"
#include "focus_measure/focus_measure_core.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace focusdepth;
  if (size < 1) return 0;
  static FocusWorkerCore* cores[3] = {};
  if (!cores[0]) {
    FocusMeasureParams vwc;
    cores[0] = new FocusWorkerCore(vwc);
    vwc.stride = 1;
    cores[1] = new FocusWorkerCore(vwc);
    FocusMeasureParams classic;
    classic.kind = FocusMeasureKind::lapm;
    classic.window = 9;
    classic.stride = 1;
    cores[2] = new FocusWorkerCore(classic);
  }
  FocusWorkerCore& core = *cores[data[0] % 3];
  msg::FocalFrame frame;
  if (!fuzz::deserialize_sample(data + 1, size - 1, frame)) return 0;
  fuzz::refuse_or_accept([&] {
    cv::Mat fm;
    const cv::Mat image = decode_focal_frame(frame);
    if (!core.process(image, "sweep 1 plane 1", fm)) (void)cv::sum(fm);
  });
  return 0;
}
