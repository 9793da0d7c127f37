#include "focus/clipped_box_sum.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace focusdepth {
namespace {

// Window sums against a direct double loop, including windows wider than the image and the re-summing period.
TEST(ClippedBoxSum, EqualsDirectSumsOverClippedWindows) {
  cv::Mat src(23, 17, CV_32F);
  cv::randu(src, -50.0, 300.0);
  ClippedBoxSum box;
  for (int k : {1, 2, 3, 4, 7, 16, 40}) {
    SCOPED_TRACE("k " + std::to_string(k));
    box.configure(src.size(), k);
    cv::Mat dst;
    box.sum(src, dst);
    for (int a = 0; a < src.rows; ++a)
      for (int b = 0; b < src.cols; ++b) {
        const int r0 = std::max(0, a - (k - 1) / 2), r1 = std::min(src.rows - 1, a + k / 2);
        const int c0 = std::max(0, b - (k - 1) / 2), c1 = std::min(src.cols - 1, b + k / 2);
        double s = 0;
        for (int r = r0; r <= r1; ++r)
          for (int c = c0; c <= c1; ++c) s += src.at<float>(r, c);
        ASSERT_NEAR(dst.at<float>(a, b), s, 1e-3 + 1e-6 * std::abs(s)) << a << "," << b;
        ASSERT_FLOAT_EQ(box.inverse_row_counts()[a] * box.inverse_col_counts()[b],
                        1.0f / float((r1 - r0 + 1) * (c1 - c0 + 1)));
      }
  }
}

}  // namespace
}  // namespace focusdepth
