#include "focus/wavelet.hpp"

#include <array>

#include "config/config_error.hpp"

namespace focusdepth {
namespace {

// Printed once with PyWavelets 1.1.1: `pywt.Wavelet('dbN').dec_lo` and `.dec_hi` (public filter constants).
constexpr std::array<double, 2> kDb1Lo{0.7071067811865476, 0.7071067811865476};
constexpr std::array<double, 2> kDb1Hi{-0.7071067811865476, 0.7071067811865476};
constexpr std::array<double, 4> kDb2Lo{-0.12940952255126037, 0.2241438680420134, 0.8365163037378079,
                                       0.48296291314453416};
constexpr std::array<double, 4> kDb2Hi{-0.48296291314453416, 0.8365163037378079, -0.2241438680420134,
                                       -0.12940952255126037};
constexpr std::array<double, 6> kDb3Lo{0.03522629188570953, -0.08544127388202666, -0.13501102001025458,
                                       0.45987750211849154, 0.8068915093110925,   0.33267055295008263};
constexpr std::array<double, 6> kDb3Hi{-0.33267055295008263, 0.8068915093110925,  -0.45987750211849154,
                                       -0.13501102001025458, 0.08544127388202666, 0.03522629188570953};
constexpr std::array<double, 8> kDb4Lo{-0.010597401785069032, 0.0328830116668852,   0.030841381835560764,
                                       -0.18703481171909309,  -0.027983769416859854, 0.6308807679298589,
                                       0.7148465705529157,    0.2303778133088965};
constexpr std::array<double, 8> kDb4Hi{-0.2303778133088965,  0.7148465705529157,    -0.6308807679298589,
                                       -0.027983769416859854, 0.18703481171909309,  0.030841381835560764,
                                       -0.0328830116668852,   -0.010597401785069032};
constexpr std::array<double, 10> kDb5Lo{0.0033357252854737712, -0.012580751999081999, -0.006241490212798274,
                                        0.07757149384004572,   -0.032244869584638375, -0.24229488706638203,
                                        0.13842814590132074,   0.7243085284377729,    0.6038292697971896,
                                        0.16010239797419293};
constexpr std::array<double, 10> kDb5Hi{-0.16010239797419293, 0.6038292697971896,    -0.7243085284377729,
                                        0.13842814590132074,  0.24229488706638203,   -0.032244869584638375,
                                        -0.07757149384004572, -0.006241490212798274, 0.012580751999081999,
                                        0.0033357252854737712};
constexpr std::array<double, 12> kDb6Lo{-0.0010773010853084796, 0.004777257510945511, 0.0005538422011614961,
                                        -0.03158203931748603,   0.027522865530305727, 0.09750160558732304,
                                        -0.12976686756726194,   -0.22626469396543983, 0.31525035170919763,
                                        0.7511339080210954,     0.49462389039845306,  0.11154074335010947};
constexpr std::array<double, 12> kDb6Hi{-0.11154074335010947, 0.49462389039845306,   -0.7511339080210954,
                                        0.31525035170919763,  0.22626469396543983,   -0.12976686756726194,
                                        -0.09750160558732304, 0.027522865530305727,  0.03158203931748603,
                                        0.0005538422011614961, -0.004777257510945511, -0.0010773010853084796};

}  // namespace

Wavelet parse_wavelet(const std::string& name) {
  if (name == "db1" || name == "haar") return Wavelet::db1;
  if (name == "db2") return Wavelet::db2;
  if (name == "db3") return Wavelet::db3;
  if (name == "db4") return Wavelet::db4;
  if (name == "db5") return Wavelet::db5;
  if (name == "db6") return Wavelet::db6;
  throw InputError("unknown wavelet '" + name + "' (expected db1..db6 or haar)");
}

std::string wavelet_name(Wavelet w) { return "db" + std::to_string(static_cast<int>(w) + 1); }

WaveletFilters wavelet_filters(Wavelet w) {
  switch (w) {
    case Wavelet::db1: return {kDb1Lo, kDb1Hi};
    case Wavelet::db2: return {kDb2Lo, kDb2Hi};
    case Wavelet::db3: return {kDb3Lo, kDb3Hi};
    case Wavelet::db4: return {kDb4Lo, kDb4Hi};
    case Wavelet::db5: return {kDb5Lo, kDb5Hi};
    case Wavelet::db6: return {kDb6Lo, kDb6Hi};
  }
  throw InputError("invalid Wavelet value " + std::to_string(static_cast<int>(w)));
}

int filter_length(Wavelet w) { return 2 * (static_cast<int>(w) + 1); }

}  // namespace focusdepth
