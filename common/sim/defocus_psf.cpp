#include "sim/defocus_psf.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "sim/defocus_blur.hpp"
#include "sim/scratch_buffer.hpp"

namespace focusdepth {
namespace {

// Kernels up to this width are applied directly; wider ones by DFT, whose cost does not grow with the kernel.
constexpr int kDirectKernelMax = 17;
// Sub-samples per pixel side where a kernel pixel is cut by the disk's edge (area error < 1/kEdgeSamples² of a px).
constexpr int kEdgeSamples = 32;
// Sub-samples per pixel side when a measured profile is rasterised.
constexpr int kProfileSamples = 8;

void normalise(cv::Mat& k) {
  const double s = cv::sum(k)[0];
  if (s > 0) k /= s;
}

// The Gaussian floor over a kernel: convolve, with room for its tails.
cv::Mat soften(const cv::Mat& k, double floor_px) {
  if (floor_px < 0.2) return k;  // as defocus_blur: below 0.2 px a Gaussian is the identity
  const int m = defocus_margin_px(floor_px);
  cv::Mat padded, out;
  cv::copyMakeBorder(k, padded, m, m, m, m, cv::BORDER_CONSTANT, cv::Scalar(0));
  const int size = 2 * static_cast<int>(std::ceil(3.0 * floor_px)) + 1;
  cv::GaussianBlur(padded, out, cv::Size(size, size), floor_px, floor_px, cv::BORDER_CONSTANT);
  normalise(out);
  return out;
}

// Circular convolution by DFT of each channel of `padded` (CV_32F, zero margins at least half the kernel wide)
// with the centred kernel; pixels whose kernel stays inside `padded` equal the linear convolution.
void dft_convolve(const cv::Mat& padded, const cv::Mat& kernel, cv::Mat& out) {
  thread_local cv::Mat image_pool, kernel_pool, spectrum_pool, kernel_spectrum_pool, result_pool;
  const cv::Size n(cv::getOptimalDFTSize(padded.cols), cv::getOptimalDFTSize(padded.rows));
  const int h = kernel.rows / 2;
  cv::Mat kbuf = scratch_view(kernel_pool, n, CV_32FC1);
  kbuf.setTo(cv::Scalar(0));
  // The kernel's centre at (0, 0), its other quadrants wrapped to the far corners.
  for (int y = 0; y < kernel.rows; ++y)
    for (int x = 0; x < kernel.cols; ++x)
      kbuf.at<float>((y - h + n.height) % n.height, (x - h + n.width) % n.width) = kernel.at<float>(y, x);
  cv::Mat kspec = scratch_view(kernel_spectrum_pool, n, CV_32FC1);
  cv::dft(kbuf, kspec);  // all rows: the kernel's upper half is wrapped to the bottom

  out.create(padded.size(), padded.type());
  const int channels = padded.channels();
  cv::Mat img = scratch_view(image_pool, n, CV_32FC1), spec = scratch_view(spectrum_pool, n, CV_32FC1);
  cv::Mat result = scratch_view(result_pool, n, CV_32FC1);
  for (int c = 0; c < channels; ++c) {
    img.setTo(cv::Scalar(0));
    const int from_to[] = {c, 0};
    cv::Mat roi = img(cv::Rect(0, 0, padded.cols, padded.rows));
    cv::mixChannels(&padded, 1, &roi, 1, from_to, 1);
    cv::dft(img, spec, 0, padded.rows);
    cv::mulSpectrums(spec, kspec, spec, 0);
    cv::dft(spec, result, cv::DFT_INVERSE | cv::DFT_SCALE | cv::DFT_REAL_OUTPUT, padded.rows);
    const int back[] = {0, c};
    const cv::Mat part = result(cv::Rect(0, 0, padded.cols, padded.rows));
    cv::mixChannels(&part, 1, &out, 1, back, 1);
  }
}

}  // namespace

PsfShape parse_psf_shape(const std::string& name) {
  if (name == "gaussian") return PsfShape::gaussian;
  if (name == "pillbox") return PsfShape::pillbox;
  if (name == "pillbox_gaussian") return PsfShape::pillbox_gaussian;
  if (name == "measured") return PsfShape::measured;
  throw std::invalid_argument("unknown PSF '" + name + "' (expected gaussian, pillbox, pillbox_gaussian or measured)");
}

const char* psf_shape_name(PsfShape shape) {
  switch (shape) {
    case PsfShape::gaussian: return "gaussian";
    case PsfShape::pillbox: return "pillbox";
    case PsfShape::pillbox_gaussian: return "pillbox_gaussian";
    case PsfShape::measured: return "measured";
  }
  return "?";
}

cv::Mat pillbox_kernel(double radius_px) {
  if (!(radius_px > 0.5)) return cv::Mat::ones(1, 1, CV_32F);
  const int h = static_cast<int>(std::ceil(radius_px + 0.5));
  cv::Mat k(2 * h + 1, 2 * h + 1, CV_32F);
  const double r2 = radius_px * radius_px;
  for (int y = -h; y <= h; ++y)
    for (int x = -h; x <= h; ++x) {
      // Nearest and farthest points of the pixel's square [x±0.5]×[y±0.5] from the centre.
      const double nx = std::max(0.0, std::abs(x) - 0.5), ny = std::max(0.0, std::abs(y) - 0.5);
      const double fx = std::abs(x) + 0.5, fy = std::abs(y) + 0.5;
      double area;
      if (fx * fx + fy * fy <= r2) area = 1.0;
      else if (nx * nx + ny * ny >= r2) area = 0.0;
      else {
        int inside = 0;
        for (int j = 0; j < kEdgeSamples; ++j)
          for (int i = 0; i < kEdgeSamples; ++i) {
            const double px = x - 0.5 + (i + 0.5) / kEdgeSamples, py = y - 0.5 + (j + 0.5) / kEdgeSamples;
            inside += px * px + py * py <= r2 ? 1 : 0;
          }
        area = static_cast<double>(inside) / (kEdgeSamples * kEdgeSamples);
      }
      k.at<float>(y + h, x + h) = static_cast<float>(area);
    }
  normalise(k);
  return k;
}

MeasuredPsf MeasuredPsf::load(const std::string& path) {
  YamlSection root = YamlSection::load_file(path);
  return from_yaml(root);
}

MeasuredPsf MeasuredPsf::from_yaml(YamlSection& root) {
  MeasuredPsf m;
  m.step_px_ = root.require<double>("radius_step_px", {1e-3, 100.0});
  if (!(m.step_px_ > 0)) root.fail("radius_step_px", "must be > 0");
  auto list = root.sections("profiles", true);
  if (list.empty()) root.fail("profiles", "needs at least one profile");
  for (auto& s : list) {
    Profile p;
    p.blur_radius_px = s.require<double>("blur_radius_px", {0.0, 1000.0});
    p.values = s.list<double>("values", {0.0, 1e30});
    if (p.values.empty()) s.fail("values", "needs at least one sample");
    if (std::all_of(p.values.begin(), p.values.end(), [](double v) { return v == 0.0; }))
      s.fail("values", "all samples are zero: no PSF");
    if (!m.profiles_.empty() && p.blur_radius_px <= m.profiles_.back().blur_radius_px)
      s.fail("blur_radius_px", "profiles must be in strictly ascending blur_radius_px");
    s.finish();
    m.profiles_.push_back(std::move(p));
  }
  root.finish();
  return m;
}

double MeasuredPsf::scale(std::size_t i, double radius_px) const {
  const double own = profiles_[i].blur_radius_px;
  return (own > 0 && radius_px > 0) ? own / radius_px : 1.0;  // profile coordinate per output px
}

double MeasuredPsf::stretched(std::size_t i, double radius_px, double rho_px) const {
  const std::vector<double>& v = profiles_[i].values;
  const double t = rho_px * scale(i, radius_px) / step_px_;
  const auto k = static_cast<std::size_t>(t);
  if (k + 1 >= v.size()) return k + 1 == v.size() && t == static_cast<double>(k) ? v[k] : 0.0;
  const double w = t - static_cast<double>(k);
  return (1.0 - w) * v[k] + w * v[k + 1];
}

int MeasuredPsf::half_width_px(double radius_px) const {
  double support = 0;
  for (std::size_t i = 0; i < profiles_.size(); ++i)
    support = std::max(support, (profiles_[i].values.size() - 1) * step_px_ / scale(i, radius_px));
  return static_cast<int>(std::ceil(support + 0.5));
}

cv::Mat MeasuredPsf::kernel(double radius_px) const {
  // The two profiles around radius_px (or the nearest one, outside the table) and the blend weight of the upper.
  std::size_t lo = 0, hi = 0;
  double w = 0;
  if (radius_px >= profiles_.back().blur_radius_px) {
    lo = hi = profiles_.size() - 1;
  } else if (radius_px > profiles_.front().blur_radius_px) {
    while (profiles_[hi].blur_radius_px < radius_px) ++hi;
    lo = hi - 1;
    w = (radius_px - profiles_[lo].blur_radius_px) / (profiles_[hi].blur_radius_px - profiles_[lo].blur_radius_px);
  }
  const int h = half_width_px(radius_px);
  const auto raster = [&](std::size_t i) {
    cv::Mat k(2 * h + 1, 2 * h + 1, CV_32F);
    for (int y = -h; y <= h; ++y)
      for (int x = -h; x <= h; ++x) {
        double sum = 0;
        for (int j = 0; j < kProfileSamples; ++j)
          for (int q = 0; q < kProfileSamples; ++q) {
            const double px = x - 0.5 + (q + 0.5) / kProfileSamples, py = y - 0.5 + (j + 0.5) / kProfileSamples;
            sum += stretched(i, radius_px, std::hypot(px, py));
          }
        k.at<float>(y + h, x + h) = static_cast<float>(sum);
      }
    normalise(k);
    return k;
  };
  cv::Mat k = raster(lo);
  if (hi != lo) k = (1.0 - w) * k + w * raster(hi);
  // A profile narrower than the sub-pixel sampling (the in-focus point) is the identity.
  if (cv::sum(k)[0] <= 0) return cv::Mat::ones(1, 1, CV_32F);
  normalise(k);
  return k;
}

cv::Mat defocus_psf_kernel(const DefocusPsf& psf, double radius_px, double floor_px) {
  switch (psf.shape) {
    case PsfShape::pillbox: return pillbox_kernel(radius_px);
    case PsfShape::pillbox_gaussian: return soften(pillbox_kernel(radius_px), floor_px);
    case PsfShape::measured:
      if (!psf.measured) throw std::invalid_argument("defocus_psf_kernel: a measured PSF without its table");
      return psf.measured->kernel(radius_px);
    case PsfShape::gaussian: break;
  }
  throw std::invalid_argument("defocus_psf_kernel: the Gaussian has no explicit kernel here (defocus_blur)");
}

int defocus_psf_margin_px(const DefocusPsf& psf, double radius_px, double floor_px) {
  switch (psf.shape) {
    case PsfShape::gaussian: return defocus_margin_px(std::hypot(radius_px, floor_px));
    case PsfShape::pillbox: return static_cast<int>(std::ceil(radius_px + 0.5)) + 1;
    case PsfShape::pillbox_gaussian:
      return static_cast<int>(std::ceil(radius_px + 0.5)) + (floor_px < 0.2 ? 1 : defocus_margin_px(floor_px));
    case PsfShape::measured: return psf.measured ? psf.measured->half_width_px(radius_px) + 1 : 1;
  }
  return 1;
}

void defocus_psf_blur(const cv::Mat& src, cv::Mat& dst, const DefocusPsf& psf, double radius_px, double floor_px,
                      cv::Rect want) {
  if (psf.shape == PsfShape::gaussian) {
    defocus_blur(src, dst, std::hypot(radius_px, floor_px), want);
    return;
  }
  CV_Assert(src.depth() == CV_32F);
  CV_Assert((want & cv::Rect(0, 0, src.cols, src.rows)) == want && !want.empty());
  const cv::Mat k = defocus_psf_kernel(psf, radius_px, floor_px);
  if (k.rows == 1) {
    src(want).copyTo(dst);
    return;
  }
  // The source pixels `want` can see, zeros beyond src.
  thread_local cv::Mat padded_pool, filtered_pool;
  const int h = k.rows / 2;
  const cv::Rect need(want.x - h, want.y - h, want.width + 2 * h, want.height + 2 * h);
  cv::Mat padded = scratch_view(padded_pool, need.size(), src.type());
  padded.setTo(cv::Scalar::all(0));
  const cv::Rect inside = need & cv::Rect(0, 0, src.cols, src.rows);
  src(inside).copyTo(padded(inside - need.tl()));
  cv::Mat filtered = scratch_view(filtered_pool, need.size(), src.type());
  if (k.rows <= kDirectKernelMax) {
    // The kernels are point-symmetric, so filter2D's correlation is the convolution.
    cv::filter2D(padded, filtered, -1, k, cv::Point(-1, -1), 0, cv::BORDER_CONSTANT | cv::BORDER_ISOLATED);
  } else {
    dft_convolve(padded, k, filtered);
  }
  filtered(cv::Rect(h, h, want.width, want.height)).copyTo(dst);
}

}  // namespace focusdepth
