#pragma once
// The Daubechies wavelets the focus measure can use (thesis §2.2.3: maximal vanishing moments, finite length).
#include <span>
#include <string>

namespace focusdepth {

enum class Wavelet { db1, db2, db3, db4, db5, db6 };

// "db1".."db6", and "haar" for db1. Throws InputError naming the accepted names.
Wavelet parse_wavelet(const std::string& name);
std::string wavelet_name(Wavelet w);  // "db1".."db6"

// Analysis filters exactly as PyWavelets 1.1 gives them (pywt.Wavelet('dbN').dec_lo / .dec_hi), length 2N.
struct WaveletFilters {
  std::span<const double> dec_lo;
  std::span<const double> dec_hi;
};
WaveletFilters wavelet_filters(Wavelet w);
int filter_length(Wavelet w);  // 2N for dbN

}  // namespace focusdepth
