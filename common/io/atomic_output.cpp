#include "io/atomic_output.hpp"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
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

// fsync of a file or a folder: rename(2) is atomic but not durable. Without the file's data on disk first, a power
// loss after the rename can leave the new name on an empty file; without the folder's, the old name.
void sync_or_throw(const fs::path& path, const std::string& name_for_errors) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0 || ::fsync(fd) != 0) {
    const std::string why = std::strerror(errno);
    if (fd >= 0) ::close(fd);
    throw InputError(name_for_errors + ": cannot flush to disk (" + why + ")");
  }
  ::close(fd);
}

fs::path folder_of(const fs::path& path) { return path.has_parent_path() ? path.parent_path() : fs::path("."); }

// Staging entries ".<stem>.<tag>-<pid>-<n><ext>" beside `target` whose process is gone: a run killed before its
// commit left them (its destructor never ran). A live process's, ours included, are left alone.
void remove_stale_beside(const fs::path& target, const std::string& tag) {
  std::string prefix(1, '.');  // appended, as in temporary_beside (GCC 12's false -Wrestrict on "." + string)
  prefix.append(target.stem().string()).append(".").append(tag).append("-");
  const std::string ext = target.extension().string();
  std::error_code ec;
  for (fs::directory_iterator it(folder_of(target), ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.size() <= prefix.size() + ext.size() || name.compare(0, prefix.size(), prefix) != 0 ||
        name.compare(name.size() - ext.size(), ext.size(), ext) != 0)
      continue;
    const std::string middle = name.substr(prefix.size(), name.size() - prefix.size() - ext.size());  // pid-n
    const std::size_t dash = middle.find('-');
    if (dash == 0 || dash == std::string::npos || dash > 9 ||
        middle.find_first_not_of("0123456789-") != std::string::npos || middle.find('-', dash + 1) != std::string::npos)
      continue;
    const long pid = std::stol(middle.substr(0, dash));
    if (pid <= 0 || pid == ::getpid() || ::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;
    std::error_code rm;
    fs::remove_all(it->path(), rm);
  }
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
  remove_stale_beside(path, "tmp");
  const fs::path tmp = temporary_beside(path, "tmp");
  try {
    {
      std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
      if (!out) throw InputError(path + ": cannot open for writing");
      out << content;
      out.flush();
      if (!out) throw InputError(path + ": write failed");
    }
    sync_or_throw(tmp, path);
  } catch (...) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw;
  }
  rename_or_throw(tmp, path);
  sync_or_throw(folder_of(path), path);
}

void write_image_atomically(const std::string& path, const cv::Mat& image, const std::vector<int>& params) {
  ensure_parent(path);
  remove_stale_beside(path, "tmp");
  const fs::path tmp = temporary_beside(path, "tmp");
  try {
    imwrite_or_throw(tmp, image, params, path);
    sync_or_throw(tmp, path);
  } catch (...) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw;
  }
  rename_or_throw(tmp, path);
  sync_or_throw(folder_of(path), path);
}

AtomicOutputDir::AtomicOutputDir(std::string dir) : dir_(std::move(dir)) {
  fs::path target(dir_);
  if (target.filename().empty()) target = target.parent_path();  // "out/" → "out"
  dir_ = target.string();
  std::error_code ec;
  if (fs::exists(target) && !fs::is_directory(target))
    throw InputError(dir_ + ": output path exists and is not a folder");
  ensure_parent(target);
  remove_stale_beside(target, "partial");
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
  for (std::size_t i = 0; i < names_.size(); ++i) sync_or_throw(fs::path(staging_) / names_[i], out[i]);
  sync_or_throw(staging_, dir_);
  std::error_code ec;
  if (!fs::exists(dir_)) {
    fs::rename(staging_, dir_, ec);  // the whole folder appears at once
    if (ec) throw InputError(dir_ + ": cannot move the finished output into place (" + ec.message() + ")");
  } else {
    for (const auto& n : names_) rename_or_throw(fs::path(staging_) / n, fs::path(dir_) / n);
    fs::remove_all(staging_, ec);
    sync_or_throw(dir_, dir_);
  }
  sync_or_throw(folder_of(fs::path(dir_)), dir_);
  committed_ = true;
  return out;
}

}  // namespace focusdepth
