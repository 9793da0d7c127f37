#pragma once
// Reading the PyWavelets fixtures written by tests/data/make_pywt_fixtures.py.
#include <opencv2/core.hpp>

#include <fstream>
#include <map>
#include <stdexcept>
#include <string>
#include <tuple>

namespace focusdepth {

struct PywtFixture {
  cv::Mat image;                                                    // CV_32F
  std::map<std::tuple<std::string, int, char>, cv::Mat> bands;      // (wavelet, level, A|H|V|D) → CV_64F
};

inline cv::Mat read_matrix(std::istream& in, int type) {
  int rows = 0, cols = 0;
  in >> rows >> cols;
  cv::Mat m(rows, cols, CV_64F);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) in >> m.at<double>(r, c);
  if (!in) throw std::runtime_error("truncated fixture matrix");
  cv::Mat out;
  m.convertTo(out, type);
  return out;
}

inline PywtFixture load_pywt_fixture(const std::string& name) {
  const std::string path = std::string(FOCUSDEPTH_TEST_DATA_DIR) + "/focus/" + name;
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  PywtFixture f;
  std::string word;
  while (in >> word) {
    if (word[0] == '#') {
      std::getline(in, word);
    } else if (word == "image") {
      f.image = read_matrix(in, CV_32F);
    } else if (word == "band") {
      std::string wavelet;
      int level = 0;
      char band = 0;
      in >> wavelet >> level >> band;
      f.bands[{wavelet, level, band}] = read_matrix(in, CV_64F);
    } else {
      throw std::runtime_error("bad record '" + word + "' in " + path);
    }
  }
  return f;
}

}  // namespace focusdepth
