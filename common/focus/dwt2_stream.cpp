#include "focus/dwt2_stream.hpp"

#include <algorithm>
#include <bit>
#include <string>

#include "config/config_error.hpp"

namespace focusdepth {

Dwt2Stream::Dwt2Stream(Wavelet w) {
  const WaveletFilters f = wavelet_filters(w);
  lo_.assign(f.dec_lo.begin(), f.dec_lo.end());
  hi_.assign(f.dec_hi.begin(), f.dec_hi.end());
  const AlignedOffsets off = aligned_offsets(w);
  first_ = std::min(off.low, off.high);
  spread_ = std::max(off.low, off.high) - first_;
  // As compute_aligned cuts them: H is high-pass down the columns and low-pass along the rows, V the reverse.
  const int lo = off.low - first_, hi = off.high - first_;
  const int rows[4] = {lo, hi, lo, hi}, cols[4] = {lo, lo, hi, hi};
  std::copy(rows, rows + 4, row_off_);
  std::copy(cols, cols + 4, col_off_);
}

void Dwt2Stream::start(cv::Size input, int keep, SimdPath path) {
  pushed_ = 0;
  made_ = 0;
  const int F = static_cast<int>(lo_.size());
  rows_ = aligned_length(input.height);
  cols_ = aligned_length(input.width);
  nr_ = rows_ + spread_;
  nc_ = cols_ + spread_;
  if (first_ + nr_ > (input.height + F - 1) / 2 || first_ + nc_ > (input.width + F - 1) / 2)
    throw InputError("dwt2: requested output window outside the transform of a " + std::to_string(input.width) + "x" +
                     std::to_string(input.height) + " image");
  row_pass_.configure(input.width, cv::Range(first_, first_ + nc_), lo_, hi_, path);
  column_kernel_ = detail::dwt2_column_kernel(F, path);
  if (input == input_ && keep == keep_) return;
  input_ = input;
  keep_ = keep;
  // Union row t is the column filter over extended rows 2t .. 2t+F-1, input rows mirror(base + e).
  const int base = 2 * first_ + 2 - F;
  row_map_.resize(2 * nr_ + F - 2);
  for (int e = 0; e < static_cast<int>(row_map_.size()); ++e) row_map_[e] = detail::mirror(base + e, input.height);
  ready_at_.resize(nr_);
  in_slots_ = 1;
  int burst = 1, run = 0;  // the most union rows one input row completes
  for (int t = 0; t < nr_; ++t) {
    const auto [lowest, highest] = std::minmax_element(row_map_.begin() + 2 * t, row_map_.begin() + 2 * t + F);
    ready_at_[t] = std::max(*highest, t > 0 ? ready_at_[t - 1] : 0);
    // Made when input row ready_at_[t] arrives: the rows it reads back to `lowest` must still be in the ring.
    in_slots_ = std::max(in_slots_, ready_at_[t] - *lowest + 1);
    run = t > 0 && ready_at_[t] == ready_at_[t - 1] ? run + 1 : 1;
    burst = std::max(burst, run);
  }
  // A consumer reads `keep` rows behind the rows one push completes, each band `spread_` union rows apart at most.
  band_slots_ = std::bit_ceil(static_cast<unsigned>(keep + spread_ + burst + 1));
  in_slots_ = std::bit_ceil(static_cast<unsigned>(in_slots_));
  row_lo_.assign(static_cast<std::size_t>(in_slots_) * nc_, 0.0f);
  row_hi_.assign(row_lo_.size(), 0.0f);
  band_ring_.assign(static_cast<std::size_t>(4) * band_slots_ * nc_, 0.0f);
}

cv::Range Dwt2Stream::push(const void* row, int depth) {
  const int r = pushed_++;
  row_pass_.filter(row, depth, ring_row(row_lo_, r), ring_row(row_hi_, r));
  const int complete_before = std::clamp(made_ - spread_, 0, rows_);
  while (made_ < nr_ && ready_at_[made_] <= r) make_union_row(made_++);
  return {complete_before, std::clamp(made_ - spread_, 0, rows_)};
}

void Dwt2Stream::make_union_row(int t) {
  const int F = static_cast<int>(lo_.size());
  const float* lo_rows[12];
  const float* hi_rows[12];
  for (int j = 0; j < F; ++j) {
    const int in = row_map_[2 * t + F - 1 - j];
    lo_rows[j] = ring_row(row_lo_, in);
    hi_rows[j] = ring_row(row_hi_, in);
  }
  float* out[4];
  for (int b = 0; b < 4; ++b)
    out[b] = band_ring_.data() + (static_cast<std::size_t>(b) * band_slots_ + (t & (band_slots_ - 1))) * nc_;
  column_kernel_(lo_rows, hi_rows, lo_.data(), hi_.data(), out[approx], out[horizontal], out[vertical], out[diagonal],
                 nc_);
}

}  // namespace focusdepth
