#include "focus/dwt2.hpp"

#include <gtest/gtest.h>

#include "config/config_error.hpp"
#include "fixtures.hpp"

namespace focusdepth {
namespace {

constexpr Wavelet kAll[] = {Wavelet::db1, Wavelet::db2, Wavelet::db3, Wavelet::db4, Wavelet::db5, Wavelet::db6};

double max_abs_diff(const cv::Mat& a32, const cv::Mat& b64) {
  EXPECT_EQ(a32.size(), b64.size());
  if (a32.size() != b64.size()) return 1e9;
  cv::Mat a;
  a32.convertTo(a, CV_64F);
  return cv::norm(a, b64, cv::NORM_INF);
}

class Dwt2VersusPywt : public ::testing::TestWithParam<const char*> {};

// dwt2 equals pywt.dwt2(mode='symmetric') to 1e-4 for db1..db6; level 2 is dwt2 of level 1's approximation.
TEST_P(Dwt2VersusPywt, BothLevelsEveryWavelet) {
  const PywtFixture f = load_pywt_fixture(GetParam());
  for (Wavelet w : kAll) {
    SCOPED_TRACE(wavelet_name(w));
    cv::Mat input = f.image;
    for (int level = 1; level <= 2; ++level) {
      SCOPED_TRACE("level " + std::to_string(level));
      const Dwt2Bands b = dwt2(input, w);
      const std::string name = wavelet_name(w);
      ASSERT_EQ(f.bands.count({name, level, 'A'}), 1u);
      EXPECT_EQ(b.approx.rows, dwt_length(input.rows, w));
      EXPECT_EQ(b.approx.cols, dwt_length(input.cols, w));
      EXPECT_LT(max_abs_diff(b.approx, f.bands.at({name, level, 'A'})), 1e-4);
      EXPECT_LT(max_abs_diff(b.horizontal, f.bands.at({name, level, 'H'})), 1e-4);
      EXPECT_LT(max_abs_diff(b.vertical, f.bands.at({name, level, 'V'})), 1e-4);
      EXPECT_LT(max_abs_diff(b.diagonal, f.bands.at({name, level, 'D'})), 1e-4);
      input = b.approx;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Fixtures, Dwt2VersusPywt, ::testing::Values("dwt2_17x23.txt", "dwt2_32x32.txt",
                                                                     "dwt2_5x7.txt"));

// The aligned window is exactly the crop of pywt's output the header promises, and a reused transform gives the
// same result as a fresh one (scratch carries nothing over).
TEST(Dwt2, AlignedIsCropOfFullAndReuseIsClean) {
  const PywtFixture f = load_pywt_fixture("dwt2_17x23.txt");
  for (Wavelet w : kAll) {
    SCOPED_TRACE(wavelet_name(w));
    Dwt2 transform(w);
    Dwt2Bands full, aligned, other;
    transform.compute_full(f.image, full);
    cv::Mat small = f.image(cv::Rect(0, 0, 9, 6)).clone();
    transform.compute_aligned(small, other);  // a different size in between
    transform.compute_aligned(f.image, aligned);
    ASSERT_EQ(aligned.diagonal.rows, 9);
    ASSERT_EQ(aligned.diagonal.cols, 12);
    const AlignedOffsets off = aligned_offsets(w);
    auto crop = [](int row_off, int col_off) { return cv::Rect(col_off, row_off, 12, 9); };
    EXPECT_EQ(cv::norm(aligned.approx, full.approx(crop(off.low, off.low)), cv::NORM_INF), 0.0);
    EXPECT_EQ(cv::norm(aligned.horizontal, full.horizontal(crop(off.high, off.low)), cv::NORM_INF), 0.0);
    EXPECT_EQ(cv::norm(aligned.vertical, full.vertical(crop(off.low, off.high)), cv::NORM_INF), 0.0);
    EXPECT_EQ(cv::norm(aligned.diagonal, full.diagonal(crop(off.high, off.high)), cv::NORM_INF), 0.0);
  }
}

TEST(Dwt2, IntegerInputsEqualTheirFloatValues) {
  cv::Mat u8(19, 26, CV_8U), u16;
  cv::randu(u8, 0, 256);
  u8.convertTo(u16, CV_16U, 257.0);
  cv::Mat f8, f16;
  u8.convertTo(f8, CV_32F);
  u16.convertTo(f16, CV_32F);
  const Dwt2Bands a = dwt2(u8, Wavelet::db3), b = dwt2(f8, Wavelet::db3);
  const Dwt2Bands c = dwt2(u16, Wavelet::db3), d = dwt2(f16, Wavelet::db3);
  EXPECT_EQ(cv::norm(a.diagonal, b.diagonal, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(a.approx, b.approx, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(c.vertical, d.vertical, cv::NORM_INF), 0.0);
}

TEST(Dwt2, RejectsBadImages) {
  EXPECT_THROW(dwt2(cv::Mat(), Wavelet::db2), InputError);
  EXPECT_THROW(dwt2(cv::Mat(8, 8, CV_32FC3, cv::Scalar::all(1)), Wavelet::db2), InputError);
  EXPECT_THROW(dwt2(cv::Mat(8, 8, CV_64F, cv::Scalar::all(1)), Wavelet::db2), InputError);
  Dwt2 t(Wavelet::db2);
  Dwt2Bands b;
  EXPECT_THROW(t.compute(cv::Mat(8, 8, CV_32F, cv::Scalar::all(1)), cv::Range(0, 6), cv::Range(0, 2), b), InputError);
}

}  // namespace
}  // namespace focusdepth

namespace focusdepth {
namespace {

double column_centroid(const cv::Mat& band) {
  double total = 0, moment = 0;
  for (int c = 0; c < band.cols; ++c) {
    const double e = cv::norm(band.col(c), cv::NORM_L2SQR);
    total += e;
    moment += c * e;
  }
  return moment / total;
}

// Every aligned band's sample a responds around pixels (2a, 2a+1): a bright column there puts each band's energy
// centroid at band column a, within 3/4 sample (db1: exactly), whichever filter runs along the rows.
TEST(Dwt2, AlignedSamplesOfEveryBandSitOnTheirPixelPair) {
  for (Wavelet w : {Wavelet::db1, Wavelet::db2, Wavelet::db3, Wavelet::db4, Wavelet::db5, Wavelet::db6}) {
    for (int x : {20, 21}) {
      SCOPED_TRACE(wavelet_name(w) + " column " + std::to_string(x));
      cv::Mat img(16, 48, CV_32F, cv::Scalar(0));
      img.col(x).setTo(100);
      img.row(5).setTo(50);  // gives the horizontal and diagonal bands energy too
      Dwt2 t(w);
      Dwt2Bands b;
      t.compute_aligned(img, b);
      const double tolerance = w == Wavelet::db1 ? 0.25 + 1e-9 : 0.75;  // offsets are rounded to whole samples
      const double column = (x - 0.5) / 2, row = (5 - 0.5) / 2;  // the pixels' positions in band samples
      EXPECT_NEAR(column_centroid(b.vertical), column, tolerance);
      EXPECT_NEAR(column_centroid(b.diagonal), column, tolerance);
      EXPECT_NEAR(column_centroid(b.approx.rowRange(6, 8)), column, tolerance);  // rows away from the bright row
      EXPECT_NEAR(column_centroid(b.horizontal.t()), row, tolerance);
      EXPECT_NEAR(column_centroid(b.approx.colRange(0, 6).t()), row, tolerance);  // columns away from the column
    }
  }
}

}  // namespace
}  // namespace focusdepth
