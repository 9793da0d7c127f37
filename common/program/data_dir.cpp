#include "program/data_dir.hpp"

#include <filesystem>
#include <system_error>

namespace focusdepth {
namespace fs = std::filesystem;

std::string data_dir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path().parent_path() / "share" / "focusdepth";
    if (fs::is_directory(installed, ec)) return installed.lexically_normal().string();
  }
  return (fs::path(FOCUSDEPTH_SOURCE_DIR) / "deploy").string();
}

std::string data_file(const std::string& relative) { return (fs::path(data_dir()) / relative).string(); }

}  // namespace focusdepth
