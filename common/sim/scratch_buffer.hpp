#pragma once
// Per-frame working images without per-frame allocation. Fresh multi-megabyte buffers cost a page fault per 4 KiB
// on first touch, which on this class of machine made a 640×480 render ten times slower than its arithmetic.
#include <opencv2/core.hpp>

namespace focusdepth {

// A `size` view of `pool` (type `type`), growing the pool only when it is too small or of another type. The view
// aliases the pool: it stays valid until the next call with the same pool. OpenCV functions given the view as
// their destination write into it in place (their create() is a no-op for a matching size and type).
cv::Mat scratch_view(cv::Mat& pool, cv::Size size, int type);

}  // namespace focusdepth
