#include "io/atomic_output.hpp"

#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "config/config_error.hpp"

namespace fs = std::filesystem;

namespace focusdepth {
namespace {

std::atomic<int> g_counter{0};

// A name unique to this process and call, in the same folder as `path` (so the rename stays on one file system).
fs::path temporary_beside(const fs::path& path, const std::string& tag) {
  const fs::path parent = path.has_parent_path() ? path.parent_path() : fs::path(".");
  const std::string unique = std::to_string(::getpid()) + "-" + std::to_string(g_counter++);
  std::string name(1, '.');  // built by appending: GCC 12 warns falsely (-Wrestrict) on "." + std::string
  name.append(path.stem().string()).append(".").append(tag).append("-").append(unique);
  name.append(path.extension().string());
  return parent / name;
}

void rename_or_throw(const fs::path& from, const fs::path& to) {
  std::error_code ec;
  fs::rename(from, to, ec);
  if (ec) {
    fs::remove(from, ec);
    throw InputError(to.string() + ": cannot move the finished file into place (" + ec.message() + ")");
  }
}

void ensure_parent(const fs::path& path) {
  if (!path.has_parent_path()) return;
  std::error_code ec;
  fs::create_directories(path.parent_path(), ec);
  if (ec) throw InputError(path.parent_path().string() + ": cannot create the folder (" + ec.message() + ")");
}

void imwrite_or_throw(const fs::path& path, const cv::Mat& image, const std::vector<int>& params,
                      const std::string& name_for_errors) {
  bool ok = false;
  try {
    ok = !image.empty() && cv::imwrite(path.string(), image, params);
  } catch (const cv::Exception& e) {
    throw InputError(name_for_errors + ": cannot write the image (" + e.what() + ")");
  }
  if (!ok) throw InputError(name_for_errors + ": cannot write the image");
}

}  // namespace

void write_file_atomically(const std::string& path, const std::string& content) {
  ensure_parent(path);
  const fs::path tmp = temporary_beside(path, "tmp");
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(path + ": cannot open for writing");
    out << content;
    out.flush();
    if (!out) {
      out.close();
      std::error_code ec;
      fs::remove(tmp, ec);
      throw InputError(path + ": write failed");
    }
  }
  rename_or_throw(tmp, path);
}

void write_image_atomically(const std::string& path, const cv::Mat& image, const std::vector<int>& params) {
  ensure_parent(path);
  const fs::path tmp = temporary_beside(path, "tmp");
  try {
    imwrite_or_throw(tmp, image, params, path);
  } catch (...) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw;
  }
  rename_or_throw(tmp, path);
}

AtomicOutputDir::AtomicOutputDir(std::string dir) : dir_(std::move(dir)) {
  fs::path target(dir_);
  if (target.filename().empty()) target = target.parent_path();  // "out/" → "out"
  dir_ = target.string();
  std::error_code ec;
  if (fs::exists(target) && !fs::is_directory(target))
    throw InputError(dir_ + ": output path exists and is not a folder");
  ensure_parent(target);
  staging_ = temporary_beside(target, "partial").string();
  fs::create_directory(staging_, ec);
  if (ec) throw InputError(dir_ + ": cannot create a staging folder beside it (" + ec.message() + ")");
}

AtomicOutputDir::~AtomicOutputDir() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);
}

std::string AtomicOutputDir::staged_path(const std::string& name) {
  if (committed_) throw std::logic_error("AtomicOutputDir: already committed");
  if (name.empty() || name.find('/') != std::string::npos || name == "." || name == "..")
    throw std::invalid_argument("AtomicOutputDir: '" + name + "' is not a plain file name");
  for (const auto& n : names_)
    if (n == name) return (fs::path(staging_) / name).string();
  names_.push_back(name);
  return (fs::path(staging_) / name).string();
}

void AtomicOutputDir::write_image(const std::string& name, const cv::Mat& image, const std::vector<int>& params) {
  imwrite_or_throw(staged_path(name), image, params, (fs::path(dir_) / name).string());
}

void AtomicOutputDir::write_text(const std::string& name, const std::string& text) {
  const std::string path = staged_path(name);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  out.flush();
  if (!out) throw InputError((fs::path(dir_) / name).string() + ": write failed");
}

std::vector<std::string> AtomicOutputDir::commit() {
  if (committed_) throw std::logic_error("AtomicOutputDir: already committed");
  std::vector<std::string> out;
  for (const auto& n : names_) {
    if (!fs::exists(fs::path(staging_) / n))
      throw InputError((fs::path(dir_) / n).string() + ": was never written");
    out.push_back((fs::path(dir_) / n).string());
  }
  std::error_code ec;
  if (!fs::exists(dir_)) {
    fs::rename(staging_, dir_, ec);  // the whole folder appears at once
    if (ec) throw InputError(dir_ + ": cannot move the finished output into place (" + ec.message() + ")");
  } else {
    for (const auto& n : names_) rename_or_throw(fs::path(staging_) / n, fs::path(dir_) / n);
    fs::remove_all(staging_, ec);
  }
  committed_ = true;
  return out;
}

}  // namespace focusdepth
