#pragma once
// Strict reading of one YAML mapping: every value is typed and range-checked, and finish() rejects any key nobody
// asked for. Errors read "FILE:LINE: key.path: what is wrong", so a typo in a deployment file is found at start-up.
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <limits>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "config/config_error.hpp"

namespace focusdepth {

template <class T>
struct Range {
  T min = std::numeric_limits<T>::lowest();
  T max = std::numeric_limits<T>::max();
};

class YamlSection {
 public:
  // `file` names the source in messages; `path` is this section's dotted key path ("" for the document root).
  YamlSection(YAML::Node node, std::string file, std::string path = "");

  // Loads a file whose top level must be a mapping. Throws ConfigError naming the file if it cannot be read or parsed.
  static YamlSection load_file(const std::string& file);
  static YamlSection from_string(const std::string& text, const std::string& name = "<string>");

  bool has(const std::string& key) const;

  // Scalars: T is double, int, int64_t, bool or std::string. `get` returns the default when the key is absent.
  template <class T>
  T require(const std::string& key, Range<T> range = {});
  template <class T>
  T get(const std::string& key, T fallback, Range<T> range = {});
  template <class T>
  std::optional<T> optional(const std::string& key, Range<T> range = {});

  // A string that must be one of `choices`.
  std::string choice(const std::string& key, const std::vector<std::string>& choices, const std::string& fallback);

  // A list of scalars (each range-checked).
  template <class T>
  std::vector<T> list(const std::string& key, Range<T> range = {});

  // A nested mapping; absent → an empty section (so `get` gives defaults), unless required.
  YamlSection section(const std::string& key, bool required = false);
  // A sequence of mappings, e.g. the frames of a sweep.
  std::vector<YamlSection> sections(const std::string& key, bool required = false);

  // Throws ConfigError naming the first key present in the file that was never read.
  void finish() const;

  // "FILE:LINE: path.key: message" — for callers that validate relations between keys.
  [[noreturn]] void fail(const std::string& key, const std::string& message) const;

  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }
  const YAML::Node& node() const { return node_; }
  std::string key_path(const std::string& key) const;
  // A key of this mapping as text; ConfigError naming the file and line when it is a mapping or list.
  std::string key_name(const YAML::Node& key) const;

 private:
  YAML::Node child(const std::string& key) const;
  template <class T>
  T convert(const YAML::Node& n, const std::string& key, Range<T> range) const;

  YAML::Node node_;
  std::string file_;
  std::string path_;
  mutable std::set<std::string> used_;
};

}  // namespace focusdepth
