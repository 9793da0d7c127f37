#include "io/frame_io.hpp"

#include <filesystem>
#include <fstream>
#include <vector>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "config/config_error.hpp"
#include "io/image_header.hpp"

namespace focusdepth {

cv::Mat load_frame_gray(const std::string& path, std::uint64_t max_pixels) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path + ": frame file does not exist");
  // A compressed image is smaller than its pixels; a file larger than 16-bit RGBA pixels of the limit is no frame.
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) throw InputError(path + ": cannot read the frame file (" + ec.message() + ")");
  if (size > max_pixels * 8 + (1u << 20))
    throw InputError(path + ": frame file of " + std::to_string(size) + " bytes is larger than any image of at most " +
                     std::to_string(max_pixels) + " pixels");
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(size));
  std::ifstream in(path, std::ios::binary);
  if (!in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(bytes.size())))
    throw InputError(path + ": cannot read the frame file");
  return decode_frame_gray(bytes, path, max_pixels);
}

cv::Mat decode_frame_gray(std::span<const std::uint8_t> bytes, const std::string& name, std::uint64_t max_pixels) {
  const std::optional<ImageHeader> header = read_image_header(bytes);
  if (!header) throw InputError(name + ": cannot decode the frame (not a PNG, TIFF, JPEG, BMP or PNM image)");
  if (header->width == 0 || header->height == 0 || header->pixels() > max_pixels)
    throw InputError(name + ": " + header->format + " header claims " + std::to_string(header->width) + "×" +
                     std::to_string(header->height) + " pixels; frames may have 1.." + std::to_string(max_pixels));
  cv::Mat raw;
  try {
    // imdecode wants a Mat; it only reads the bytes.
    const cv::Mat buffer(1, static_cast<int>(bytes.size()), CV_8U, const_cast<std::uint8_t*>(bytes.data()));
    raw = cv::imdecode(buffer, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    throw InputError(name + ": cannot decode the frame (" + e.what() + ")");
  }
  if (raw.empty()) throw InputError(name + ": cannot decode the frame (not a readable PNG/TIFF image)");
  // The header read above is ours, the decoder OpenCV's: what it made must be what was allowed.
  if (raw.total() > max_pixels) throw InputError(name + ": decoded frame is larger than its header said");
  if (raw.depth() != CV_8U && raw.depth() != CV_16U)
    throw InputError(name + ": unsupported pixel depth (need 8- or 16-bit, got OpenCV depth " +
                     std::to_string(raw.depth()) + ")");
  try {
    switch (raw.channels()) {
      case 1: return raw;
      case 3: {
        cv::Mat gray;
        cv::cvtColor(raw, gray, cv::COLOR_BGR2GRAY);
        return gray;
      }
      case 4: {
        cv::Mat gray;
        cv::cvtColor(raw, gray, cv::COLOR_BGRA2GRAY);
        return gray;
      }
      default:
        break;
    }
  } catch (const cv::Exception& e) {
    throw InputError(name + ": cannot convert the frame to grey (" + e.what() + ")");
  }
  throw InputError(name + ": unsupported channel count " + std::to_string(raw.channels()) +
                   " (need gray, BGR or BGRA)");
}

std::string size_text(cv::Size s) { return std::to_string(s.width) + "×" + std::to_string(s.height); }

void FrameSizeCheck::check(const cv::Mat& frame, const std::string& frame_name) {
  if (!first_) {
    first_ = frame.size();
    first_name_ = frame_name;
    return;
  }
  if (frame.size() != *first_)
    throw InputError(frame_name + ": frame size " + size_text(frame.size()) + " differs from " + size_text(*first_) +
                     " of the first frame " + first_name_);
}

}  // namespace focusdepth
