#include "focus/focus_measure.hpp"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

#include "config/config_error.hpp"
#include "focus/dwt2.hpp"
#include "vwc_reference.hpp"

namespace focusdepth {
namespace {

cv::Mat texture(cv::Size size, int seed) {
  cv::RNG rng(seed);
  cv::Mat noise(size, CV_32F);
  rng.fill(noise, cv::RNG::UNIFORM, 0.0, 255.0);
  cv::Mat img;
  cv::GaussianBlur(noise, img, cv::Size(0, 0), 0.7);  // natural-ish texture with energy in both octaves
  return img;
}

FocusMeasureParams vwc(int levels, int window, int stride, Wavelet w) {
  FocusMeasureParams p;
  p.kind = FocusMeasureKind::vwc;
  p.levels = levels;
  p.window = window;
  p.stride = stride;
  p.wavelet = w;
  return p;
}

// Eqs. 2.11–2.13 evaluated literally: for each band sample, the mean of each detail band over its window, then the
// summed squared deviations divided by the window's sample count. Bands: pywt's output cropped at the aligned offset.
cv::Mat naive_vwc_level(const Dwt2Bands& full, Wavelet w, cv::Size aligned, int k) {
  const AlignedOffsets off = aligned_offsets(w);
  auto crop = [&](const cv::Mat& band, int row_off, int col_off) {
    cv::Mat d;
    band(cv::Rect(col_off, row_off, aligned.width, aligned.height)).convertTo(d, CV_64F);
    return d;
  };
  reference::Bands bands;
  bands.horizontal = crop(full.horizontal, off.high, off.low);
  bands.vertical = crop(full.vertical, off.low, off.high);
  bands.diagonal = crop(full.diagonal, off.high, off.high);
  return reference::reference_level(bands, k);
}

cv::Mat aligned_crop(const cv::Mat& m, Wavelet w, cv::Size aligned) {
  const int off = aligned_offsets(w).low;
  return m(cv::Rect(off, off, aligned.width, aligned.height)).clone();
}

double max_rel_diff(const cv::Mat& fm32, const cv::Mat& ref64) {
  cv::Mat a;
  fm32.convertTo(a, CV_64F);
  double ref_max = 0;
  cv::minMaxLoc(ref64, nullptr, &ref_max);
  return cv::norm(a, ref64, cv::NORM_INF) / ref_max;
}

TEST(Vwc, Level1EqualsDirectEvaluationOfEquations211To213) {
  const cv::Mat img = texture({37, 29}, 1);
  for (Wavelet w : {Wavelet::db1, Wavelet::db2, Wavelet::db3, Wavelet::db6}) {
    for (int window : {4, 5, 8, 12, 21}) {
      SCOPED_TRACE(wavelet_name(w) + " window " + std::to_string(window));
      auto m = make_focus_measure(vwc(1, window, 2, w));
      cv::Mat fm;
      m->compute(img, fm);
      const cv::Size aligned(aligned_length(img.cols), aligned_length(img.rows));
      ASSERT_EQ(fm.size(), aligned);
      const cv::Mat ref = naive_vwc_level(dwt2(img, w), w, aligned, window / 2);
      EXPECT_LT(max_rel_diff(fm, ref), 1e-5);
    }
  }
}

// Level 2: the same equations on dwt2 of level 1's approximation with the window halved again, interpolated
// bilinearly onto level 1's grid (level-2 sample c centred between level-1 samples 2c and 2c+1) and added.
TEST(Vwc, Level2AddsHalfWindowVarianceOfTheApproximation) {
  const cv::Mat img = texture({40, 34}, 2);
  const Wavelet w = Wavelet::db2;
  const int window = 12;
  for (double weight : {1.0, 0.25}) {
    FocusMeasureParams p = vwc(2, window, 2, w);
    p.level2_weight = weight;
    auto m = make_focus_measure(p);
    cv::Mat fm;
    m->compute(img, fm);

    const cv::Size a1(aligned_length(img.cols), aligned_length(img.rows));
    const Dwt2Bands full1 = dwt2(img, w);
    const cv::Mat ref1 = naive_vwc_level(full1, w, a1, window / 2);
    const cv::Mat approx1 = aligned_crop(full1.approx, w, a1);
    const cv::Size a2(aligned_length(a1.width), aligned_length(a1.height));
    const cv::Mat ref2 = naive_vwc_level(dwt2(approx1, w), w, a2, window / 4);
    const cv::Mat ref = ref1 + weight * reference::reference_resample(ref2, a1, 2.0, 0.5, 1);
    EXPECT_LT(max_rel_diff(fm, ref), 1e-5) << "weight " << weight;
  }
}

// first_level L: the same measure on the approximation of L − 1 levels of dwt2. So VWC from level 2 with window 2W
// on a frame equals VWC from level 1 with window W on the frame's aligned level-1 approximation, sample for sample
// on the native grid (there one sample per 4x4 pixels).
TEST(Vwc, FirstLevelTwoIsLevelOneOfTheApproximation) {
  const cv::Mat img = texture({72, 60}, 5);
  const Wavelet w = Wavelet::db3;
  for (int levels : {1, 2}) {
    SCOPED_TRACE("levels " + std::to_string(levels));
    FocusMeasureParams deep = vwc(levels, 24, 4, w);
    deep.first_level = 2;
    const cv::Size a1(aligned_length(img.cols), aligned_length(img.rows));
    const cv::Mat approx = aligned_crop(dwt2(img, w).approx, w, a1);
    auto m = make_focus_measure(deep);
    auto ref_measure = make_focus_measure(vwc(levels, 12, 2, w));
    cv::Mat fm, ref;
    m->compute(img, fm);
    ref_measure->compute(approx, ref);
    // Stride 4 puts cell r's centre at 4r + 1.5, the level-2 sample r's centre: the native grid itself.
    ASSERT_EQ(fm.size(), cv::Size((img.cols + 3) / 4, (img.rows + 3) / 4));
    ASSERT_EQ(ref.size(), cv::Size(aligned_length(a1.width), aligned_length(a1.height)));
    cv::Mat ref64;
    ref.convertTo(ref64, CV_64F);
    EXPECT_LT(max_rel_diff(fm, ref64), 1e-5);
  }
}

// Why first_level exists: a coarser level's focus response falls more slowly with blur.
TEST(Vwc, DeeperFirstLevelRespondsOverMoreBlur) {
  const cv::Mat sharp = texture({128, 128}, 6);
  cv::Mat blurred;
  cv::GaussianBlur(sharp, blurred, cv::Size(0, 0), 3.0);
  auto retained = [&](int first_level) {
    FocusMeasureParams p = vwc(2, 32, 2, Wavelet::db3);
    p.first_level = first_level;
    auto m = make_focus_measure(p);
    cv::Mat a, b;
    m->compute(sharp, a);
    m->compute(blurred, b);
    return cv::mean(b)[0] / cv::mean(a)[0];
  };
  const double level1 = retained(1), level3 = retained(3);
  EXPECT_LT(level1, 0.05);  // levels 1-2 have all but lost a 3 px blur
  EXPECT_GT(level3, 5 * level1);
}

TEST(FocusMeasure, EveryMeasureIsLargerOnSharpThanBlurred) {
  const cv::Mat sharp = texture({64, 48}, 3);
  cv::Mat blurred;
  cv::GaussianBlur(sharp, blurred, cv::Size(0, 0), 2.0);
  for (FocusMeasureKind kind :
       {FocusMeasureKind::vwc, FocusMeasureKind::lapm, FocusMeasureKind::teng, FocusMeasureKind::glva}) {
    SCOPED_TRACE(focus_measure_kind_name(kind));
    FocusMeasureParams p;
    p.kind = kind;
    p.window = 8;
    auto m = make_focus_measure(p);
    cv::Mat a, b;
    m->compute(sharp, a);
    m->compute(blurred, b);
    ASSERT_EQ(a.size(), b.size());
    const double larger = cv::countNonZero(a > b) / double(a.total());
    EXPECT_GT(larger, 0.99);
    double min_value = 0;
    cv::minMaxLoc(b, &min_value);
    EXPECT_GE(min_value, 0.0);
  }
}

TEST(FocusMeasure, OutputSizeIsCeilOfFrameOverStride) {
  for (FocusMeasureKind kind : {FocusMeasureKind::vwc, FocusMeasureKind::lapm}) {
    for (int stride : {1, 2, 3, 4}) {
      FocusMeasureParams p;
      p.kind = kind;
      p.window = 8;
      p.stride = stride;
      auto m = make_focus_measure(p);
      EXPECT_EQ(m->output_size({640, 480}), cv::Size(640 / stride + (640 % stride != 0), 480 / stride + (480 % stride != 0)));
      const cv::Mat img = texture({33, 21}, 4);
      cv::Mat fm;
      m->compute(img, fm);
      EXPECT_EQ(fm.size(), m->output_size(img.size()));
      EXPECT_EQ(fm.type(), CV_32F);
    }
  }
  FocusMeasureParams p;
  EXPECT_EQ(make_focus_measure(p)->output_size({640, 480}), cv::Size(320, 240));
}

// Stride s samples the measure at the centre of each s x s cell: VWC's stride 4 cell centre lies midway between four
// band samples (their mean), stride 1 interpolates the band grid; a classic measure at odd stride is a plain sample.
TEST(FocusMeasure, StrideSamplesTheCellCentres) {
  const cv::Mat img = texture({48, 40}, 5);
  cv::Mat fm1, fm2, fm4;
  make_focus_measure(vwc(2, 8, 1, Wavelet::db2))->compute(img, fm1);
  make_focus_measure(vwc(2, 8, 2, Wavelet::db2))->compute(img, fm2);
  make_focus_measure(vwc(2, 8, 4, Wavelet::db2))->compute(img, fm4);
  for (int r = 0; r < fm4.rows; ++r)
    for (int c = 0; c < fm4.cols; ++c) {
      const float mean = (fm2.at<float>(2 * r, 2 * c) + fm2.at<float>(2 * r, 2 * c + 1) +
                          fm2.at<float>(2 * r + 1, 2 * c) + fm2.at<float>(2 * r + 1, 2 * c + 1)) / 4;
      EXPECT_NEAR(fm4.at<float>(r, c), mean, 1e-4 * (1 + mean));
    }
  // Pixel (2a+1, 2b+1) sits a quarter band sample after band sample (a, b).
  for (int a = 0; a + 1 < fm2.rows; a += 3)
    for (int b = 0; b + 1 < fm2.cols; b += 3) {
      const float top = 0.75f * fm2.at<float>(a, b) + 0.25f * fm2.at<float>(a, b + 1);
      const float bottom = 0.75f * fm2.at<float>(a + 1, b) + 0.25f * fm2.at<float>(a + 1, b + 1);
      const float expected = 0.75f * top + 0.25f * bottom;
      EXPECT_NEAR(fm1.at<float>(2 * a + 1, 2 * b + 1), expected, 1e-4 * (1 + expected));
    }
  FocusMeasureParams p;
  p.kind = FocusMeasureKind::teng;
  p.window = 5;
  cv::Mat full, third;
  p.stride = 1;
  make_focus_measure(p)->compute(img, full);
  p.stride = 3;
  make_focus_measure(p)->compute(img, third);
  for (int r = 0; r < third.rows; ++r)
    for (int c = 0; c < third.cols; ++c) {
      const int y = std::min(3 * r + 1, img.rows - 1), x = std::min(3 * c + 1, img.cols - 1);
      EXPECT_FLOAT_EQ(third.at<float>(r, c), full.at<float>(y, x));
    }
}

// The classics against their definitions on one interior pixel (window 3: a 3x3 mean).
TEST(FocusMeasure, ClassicsMatchTheirDefinitions) {
  const cv::Mat img = texture({20, 20}, 6);
  const int y = 9, x = 11;
  auto px = [&](int r, int c) { return double(img.at<float>(r, c)); };
  double lapm = 0, teng = 0, s1 = 0, s2 = 0;
  for (int r = y - 1; r <= y + 1; ++r)
    for (int c = x - 1; c <= x + 1; ++c) {
      lapm += std::abs(2 * px(r, c) - px(r, c - 1) - px(r, c + 1)) + std::abs(2 * px(r, c) - px(r - 1, c) - px(r + 1, c));
      const double gx = px(r - 1, c + 1) + 2 * px(r, c + 1) + px(r + 1, c + 1) - px(r - 1, c - 1) - 2 * px(r, c - 1) -
                        px(r + 1, c - 1);
      const double gy = px(r + 1, c - 1) + 2 * px(r + 1, c) + px(r + 1, c + 1) - px(r - 1, c - 1) - 2 * px(r - 1, c) -
                        px(r - 1, c + 1);
      teng += gx * gx + gy * gy;
      s1 += px(r, c);
      s2 += px(r, c) * px(r, c);
    }
  const double expected[] = {lapm / 9, teng / 9, s2 / 9 - (s1 / 9) * (s1 / 9)};
  const FocusMeasureKind kinds[] = {FocusMeasureKind::lapm, FocusMeasureKind::teng, FocusMeasureKind::glva};
  for (int i = 0; i < 3; ++i) {
    FocusMeasureParams p;
    p.kind = kinds[i];
    p.window = 3;
    p.stride = 1;
    cv::Mat fm;
    make_focus_measure(p)->compute(img, fm);
    EXPECT_NEAR(fm.at<float>(y, x), expected[i], 1e-4 * expected[i]) << focus_measure_kind_name(kinds[i]);
  }
}

TEST(FocusMeasure, AcceptsEveryPixelDepthAtAnyScale) {
  cv::Mat u8(30, 30, CV_8U);
  cv::randu(u8, 0, 256);
  cv::Mat f32, u16;
  u8.convertTo(f32, CV_32F);
  u8.convertTo(u16, CV_16U);
  auto m = make_focus_measure(vwc(2, 8, 2, Wavelet::db2));
  cv::Mat a, b, c;
  m->compute(u8, a);
  m->compute(f32, b);
  m->compute(u16, c);
  EXPECT_LT(cv::norm(a, b, cv::NORM_INF), 1e-3);
  EXPECT_LT(cv::norm(a, c, cv::NORM_INF), 1e-3);
  const cv::Mat roi = f32(cv::Rect(3, 2, 20, 17));  // a non-contiguous view
  m->compute(roi, a);
  m->compute(roi.clone(), b);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
}

TEST(FocusMeasure, RejectsBadFrames) {
  for (FocusMeasureKind kind : {FocusMeasureKind::vwc, FocusMeasureKind::glva}) {
    FocusMeasureParams p;
    p.kind = kind;
    p.window = 16;
    auto m = make_focus_measure(p);
    cv::Mat fm;
    EXPECT_THROW(m->compute(cv::Mat(), fm), InputError);
    EXPECT_THROW(m->compute(cv::Mat(32, 32, CV_8UC3, cv::Scalar::all(9)), fm), InputError);
    EXPECT_THROW(m->compute(cv::Mat(32, 32, CV_64F, cv::Scalar::all(9)), fm), InputError);
    EXPECT_THROW(m->compute(cv::Mat(32, 32, CV_8S, cv::Scalar::all(9)), fm), InputError);
    EXPECT_THROW(m->compute(cv::Mat(15, 64, CV_8U, cv::Scalar::all(9)), fm), InputError);  // window too large
    cv::Mat nan_frame = texture({32, 32}, 7);
    nan_frame.at<float>(10, 12) = std::numeric_limits<float>::quiet_NaN();
    EXPECT_THROW(m->compute(nan_frame, fm), InputError);
    nan_frame.at<float>(10, 12) = std::numeric_limits<float>::infinity();
    EXPECT_THROW(m->compute(nan_frame, fm), InputError);
    try {
      m->compute(cv::Mat(15, 64, CV_8U, cv::Scalar::all(9)), fm);
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("64x15"), std::string::npos) << e.what();
    }
  }
}

TEST(FocusMeasureParams, RejectsInvalidOperators) {
  EXPECT_THROW(make_focus_measure(vwc(2, 7, 2, Wavelet::db2)), ConfigError);  // level 2 would get a 1-sample window
  EXPECT_THROW(make_focus_measure(vwc(1, 3, 2, Wavelet::db2)), ConfigError);
  EXPECT_THROW(make_focus_measure(vwc(3, 16, 2, Wavelet::db2)), ConfigError);
  EXPECT_THROW(make_focus_measure(vwc(2, 16, 0, Wavelet::db2)), ConfigError);
  EXPECT_NO_THROW(make_focus_measure(vwc(1, 4, 1, Wavelet::db1)));
  EXPECT_NO_THROW(make_focus_measure(vwc(2, 8, 1, Wavelet::db1)));
  FocusMeasureParams deep = vwc(2, 31, 2, Wavelet::db3);
  deep.first_level = 3;  // level 4 needs 2x2 samples of 16 px: a 32 px window
  EXPECT_THROW(make_focus_measure(deep), ConfigError);
  deep.window = 32;
  EXPECT_NO_THROW(make_focus_measure(deep));
  deep.first_level = 5;
  EXPECT_THROW(make_focus_measure(deep), ConfigError);
  deep.first_level = 0;
  EXPECT_THROW(make_focus_measure(deep), ConfigError);
  FocusMeasureParams classic = vwc(2, 32, 2, Wavelet::db3);
  classic.kind = FocusMeasureKind::lapm;
  classic.first_level = 2;
  EXPECT_THROW(make_focus_measure(classic), ConfigError);  // only vwc has levels
}

TEST(FocusMeasureParams, FromYaml) {
  auto s = YamlSection::from_string("measure: teng\nwindow: 9\nstride: 3\n", "focus.yaml");
  const FocusMeasureParams p = FocusMeasureParams::from_yaml(s);
  EXPECT_EQ(p.kind, FocusMeasureKind::teng);
  EXPECT_EQ(p.window, 9);
  EXPECT_EQ(p.stride, 3);
  EXPECT_EQ(p.levels, FocusMeasureParams{}.levels);

  auto v = YamlSection::from_string("measure: vwc\nlevels: 1\nwavelet: haar\nwindow: 6\nlevel2_weight: 0.5\n");
  const FocusMeasureParams q = FocusMeasureParams::from_yaml(v);
  EXPECT_EQ(q.wavelet, Wavelet::db1);
  EXPECT_EQ(q.levels, 1);
  EXPECT_DOUBLE_EQ(q.level2_weight, 0.5);
  EXPECT_EQ(q.first_level, 1);
  auto d = YamlSection::from_string("measure: vwc\nfirst_level: 3\nwindow: 32\n");
  EXPECT_EQ(FocusMeasureParams::from_yaml(d).first_level, 3);

  auto expect_error = [](const std::string& text, const std::string& key) {
    auto sec = YamlSection::from_string(text, "focus.yaml");
    try {
      FocusMeasureParams::from_yaml(sec);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("focus.yaml"), std::string::npos) << e.what();
    }
  };
  expect_error("measure: sml\n", "measure");
  expect_error("levels: 3\n", "levels");
  expect_error("window: 0\n", "window");
  expect_error("stride: 0\n", "stride");
  expect_error("wavelet: db9\n", "wavelet");
  expect_error("window: 7\n", "window");  // too small for two levels
  expect_error("first_level: 3\n", "window");  // the default 12 px window is too small for levels 3-4
  expect_error("first_level: 5\nwindow: 128\n", "first_level");
  expect_error("measure: teng\nfirst_level: 2\n", "first_level");
  expect_error("windwo: 8\n", "windwo");  // unknown key
}

}  // namespace
}  // namespace focusdepth

namespace focusdepth {
namespace {

// A worker computes frame after frame into one output: same size, same buffer, and the result does not depend on
// what the operator saw before (its scratch carries nothing over).
TEST(FocusMeasure, ReusesItsOutputAndCarriesNothingOver) {
  cv::Mat a(64, 80, CV_8U), b(40, 48, CV_8U);
  cv::randu(a, 0, 256);
  cv::randu(b, 0, 256);
  for (FocusMeasureKind kind : {FocusMeasureKind::vwc, FocusMeasureKind::lapm}) {
    FocusMeasureParams p;
    p.kind = kind;
    auto m = make_focus_measure(p);
    cv::Mat fm, first;
    m->compute(a, fm);
    first = fm.clone();
    const uchar* buffer = fm.data;
    m->compute(a, fm);
    EXPECT_EQ(fm.data, buffer);
    m->compute(b, fm);
    m->compute(a, fm);
    EXPECT_EQ(cv::norm(fm, first, cv::NORM_INF), 0.0) << focus_measure_kind_name(kind);
  }
}

}  // namespace
}  // namespace focusdepth
