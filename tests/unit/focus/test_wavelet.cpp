#include "focus/wavelet.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "config/config_error.hpp"

namespace focusdepth {
namespace {

TEST(Wavelet, ParsesNamesAndHaar) {
  EXPECT_EQ(parse_wavelet("db1"), Wavelet::db1);
  EXPECT_EQ(parse_wavelet("haar"), Wavelet::db1);
  EXPECT_EQ(parse_wavelet("db4"), Wavelet::db4);
  EXPECT_EQ(parse_wavelet("db6"), Wavelet::db6);
  EXPECT_EQ(wavelet_name(Wavelet::db3), "db3");
  EXPECT_THROW(parse_wavelet("db7"), InputError);
  EXPECT_THROW(parse_wavelet(""), InputError);
  EXPECT_THROW(parse_wavelet("sym4"), InputError);
}

// The embedded constants are orthonormal Daubechies filters: a typo in one digit breaks these identities.
TEST(Wavelet, FiltersAreOrthonormalQuadratureMirrors) {
  for (Wavelet w : {Wavelet::db1, Wavelet::db2, Wavelet::db3, Wavelet::db4, Wavelet::db5, Wavelet::db6}) {
    SCOPED_TRACE(wavelet_name(w));
    const WaveletFilters f = wavelet_filters(w);
    const int n = filter_length(w);
    ASSERT_EQ(static_cast<int>(f.dec_lo.size()), n);
    ASSERT_EQ(static_cast<int>(f.dec_hi.size()), n);
    EXPECT_NEAR(std::accumulate(f.dec_lo.begin(), f.dec_lo.end(), 0.0), std::sqrt(2.0), 1e-12);
    EXPECT_NEAR(std::accumulate(f.dec_hi.begin(), f.dec_hi.end(), 0.0), 0.0, 1e-12);
    for (int k = 0; k < n; ++k) EXPECT_NEAR(f.dec_hi[k], (k % 2 ? 1 : -1) * f.dec_lo[n - 1 - k], 1e-15);
    // Orthogonal to its own even shifts.
    for (int shift = 0; shift < n; shift += 2) {
      double dot = 0;
      for (int k = 0; k + shift < n; ++k) dot += f.dec_lo[k] * f.dec_lo[k + shift];
      EXPECT_NEAR(dot, shift == 0 ? 1.0 : 0.0, 1e-10) << "shift " << shift;
    }
  }
}

}  // namespace
}  // namespace focusdepth
