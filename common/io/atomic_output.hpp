#pragma once
// Outputs that appear whole or not at all. A tool that fails halfway (a bad frame, a full disk) must not leave a
// depth.tiff from this run beside a depth.png from the last one: every file is written under a staging name first and
// renamed into place only when all of them succeeded. rename(2) within one file system is atomic; the files and
// their folder are fsync'ed before and after it, so what was renamed is on disk. Staging names a killed run left
// behind (its process gone) are removed by the next write beside them.
#include <opencv2/core.hpp>

#include <string>
#include <vector>

namespace focusdepth {

// Writes `content` to `path` through a temporary file in the same folder, then renames it over `path`.
// Throws InputError naming the path if it cannot be written.
void write_file_atomically(const std::string& path, const std::string& content);

// cv::imwrite through a temporary name (same extension, so the format is kept) and a rename.
void write_image_atomically(const std::string& path, const cv::Mat& image, const std::vector<int>& params = {});

// An output directory committed whole. Files go into a hidden staging folder beside `dir`
// (<parent>/.<name>.partial-<pid>-<n>); commit() moves them into `dir` (renaming the staging folder itself when `dir`
// does not exist yet). Destroyed without commit(), the staging folder and everything in it is removed.
class AtomicOutputDir {
 public:
  explicit AtomicOutputDir(std::string dir);
  ~AtomicOutputDir();
  AtomicOutputDir(const AtomicOutputDir&) = delete;
  AtomicOutputDir& operator=(const AtomicOutputDir&) = delete;

  // Where to write the file `name` (a plain file name, no folders) before commit.
  std::string staged_path(const std::string& name);
  void write_image(const std::string& name, const cv::Mat& image, const std::vector<int>& params = {});
  void write_text(const std::string& name, const std::string& text);

  // Moves every staged file into dir(). Returns the final paths, in the order they were staged.
  std::vector<std::string> commit();

  const std::string& dir() const { return dir_; }
  bool committed() const { return committed_; }

 private:
  std::string dir_;
  std::string staging_;
  std::vector<std::string> names_;
  bool committed_ = false;
};

}  // namespace focusdepth
