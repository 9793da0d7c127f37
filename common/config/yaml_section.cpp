#include "config/yaml_section.hpp"

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

namespace focusdepth {
namespace {

std::string where(const std::string& file, const YAML::Node& n) {
  std::ostringstream s;
  s << file;
  const YAML::Mark m = n.Mark();
  if (m.line >= 0) s << ':' << (m.line + 1);
  return s.str();
}

// yaml-cpp keeps both of `sweeps: 3` … `sweeps: 0` and a lookup finds the first: the file would say one thing and
// do another. Checked over the whole document at load, every mapping at any depth.
void reject_repeated_keys(const YAML::Node& n, const std::string& file, const std::string& path) {
  if (n.IsSequence()) {
    for (std::size_t i = 0; i < n.size(); ++i) reject_repeated_keys(n[i], file, path + "[" + std::to_string(i) + "]");
  }
  if (!n.IsMap()) return;
  std::map<std::string, YAML::Mark> seen;
  for (auto it = n.begin(); it != n.end(); ++it) {
    if (!it->first.IsScalar()) continue;  // refused by name when the section is read (key_name)
    const std::string k = it->first.Scalar();
    const std::string key_path = path.empty() ? k : path + "." + k;
    const auto [first, inserted] = seen.emplace(k, it->first.Mark());
    if (!inserted) {
      throw ConfigError(where(file, it->first) + ": " + key_path + ": given twice (first at line " +
                        std::to_string(first->second.line + 1) + ")");
    }
    reject_repeated_keys(it->second, file, key_path);
  }
}

template <class T>
constexpr const char* type_name() {
  if constexpr (std::is_same_v<T, bool>) return "a boolean (true/false)";
  else if constexpr (std::is_integral_v<T>) return "an integer";
  else if constexpr (std::is_floating_point_v<T>) return "a number";
  else return "a string";
}

}  // namespace

YamlSection::YamlSection(YAML::Node node, std::string file, std::string path)
    : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)) {
  if (node_.IsDefined() && !node_.IsNull() && !node_.IsMap()) {
    throw ConfigError(where(file_, node_) + ": " + (path_.empty() ? std::string("document") : path_) +
                      ": expected a mapping of keys to values");
  }
}

YamlSection YamlSection::load_file(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw ConfigError(file + ": cannot open for reading");
  std::stringstream buf;
  buf << in.rdbuf();
  return from_string(buf.str(), file);
}

YamlSection YamlSection::from_string(const std::string& text, const std::string& name) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(name + ":" + std::to_string(e.mark.line + 1) + ": YAML syntax error: " + e.msg);
  }
  if (root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  reject_repeated_keys(root, name, "");
  return YamlSection(root, name, "");
}

std::string YamlSection::key_path(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

void YamlSection::fail(const std::string& key, const std::string& message) const {
  YAML::Node n = child(key);
  throw ConfigError(where(file_, n.IsDefined() ? n : node_) + ": " + key_path(key) + ": " + message);
}

bool YamlSection::has(const std::string& key) const {
  if (!node_.IsMap()) return false;
  return static_cast<bool>(node_[key]);
}

YAML::Node YamlSection::child(const std::string& key) const {
  if (!node_.IsMap()) return YAML::Node();
  // const access never inserts into the node
  const YAML::Node& cn = node_;
  YAML::Node n = cn[key];
  return n;
}

template <class T>
T YamlSection::convert(const YAML::Node& n, const std::string& key, Range<T> range) const {
  if (!n.IsScalar()) fail(key, std::string("expected ") + type_name<T>());
  T value{};
  try {
    if constexpr (std::is_same_v<T, bool>) {
      value = n.as<bool>();
    } else if constexpr (std::is_integral_v<T>) {
      // yaml-cpp accepts "1.5" as int by truncation in some versions; insist on an integer literal.
      const std::string s = n.Scalar();
      std::size_t pos = 0;
      // Base 10 always: with base 0, `index: 010` read as 8 and `0x10` as 16.
      long long v = std::stoll(s, &pos, 10);
      if (pos != s.size()) throw std::invalid_argument(s);
      if (v < static_cast<long long>(std::numeric_limits<T>::lowest()) ||
          v > static_cast<long long>(std::numeric_limits<T>::max()))
        throw std::out_of_range(s);
      value = static_cast<T>(v);
    } else if constexpr (std::is_floating_point_v<T>) {
      value = n.as<T>();
      if (!std::isfinite(value)) fail(key, "must be a finite number, got '" + n.Scalar() + "'");
    } else {
      value = n.as<std::string>();
    }
  } catch (const ConfigError&) {
    throw;
  } catch (const std::exception&) {
    fail(key, std::string("expected ") + type_name<T>() + ", got '" + n.Scalar() + "'");
  }
  if constexpr (!std::is_same_v<T, bool> && !std::is_same_v<T, std::string>) {
    if (value < range.min || value > range.max) {
      std::ostringstream s;
      s << "value " << value << " is out of range [" << range.min << ", " << range.max << "]";
      fail(key, s.str());
    }
  }
  return value;
}

template <class T>
T YamlSection::require(const std::string& key, Range<T> range) {
  used_.insert(key);
  YAML::Node n = child(key);
  if (!n.IsDefined() || n.IsNull()) {
    throw ConfigError(where(file_, node_) + ": " + key_path(key) + ": required key is missing");
  }
  return convert<T>(n, key, range);
}

template <class T>
T YamlSection::get(const std::string& key, T fallback, Range<T> range) {
  used_.insert(key);
  YAML::Node n = child(key);
  if (!n.IsDefined() || n.IsNull()) return fallback;
  return convert<T>(n, key, range);
}

template <class T>
std::optional<T> YamlSection::optional(const std::string& key, Range<T> range) {
  used_.insert(key);
  YAML::Node n = child(key);
  if (!n.IsDefined() || n.IsNull()) return std::nullopt;
  return convert<T>(n, key, range);
}

std::string YamlSection::choice(const std::string& key, const std::vector<std::string>& choices,
                                const std::string& fallback) {
  const std::string v = get<std::string>(key, fallback);
  for (const auto& c : choices)
    if (c == v) return v;
  std::string all;
  for (const auto& c : choices) all += (all.empty() ? "" : ", ") + c;
  fail(key, "'" + v + "' is not one of: " + all);
}

template <class T>
std::vector<T> YamlSection::list(const std::string& key, Range<T> range) {
  used_.insert(key);
  YAML::Node n = child(key);
  std::vector<T> out;
  if (!n.IsDefined() || n.IsNull()) return out;
  if (!n.IsSequence()) fail(key, std::string("expected a list of ") + type_name<T>());
  YamlSection wrap(YAML::Node(YAML::NodeType::Map), file_, key_path(key));
  for (std::size_t i = 0; i < n.size(); ++i) {
    wrap.node_ = YAML::Node(YAML::NodeType::Map);
    wrap.node_[std::to_string(i)] = n[i];
    out.push_back(wrap.convert<T>(n[i], std::to_string(i), range));
  }
  return out;
}

YamlSection YamlSection::section(const std::string& key, bool required) {
  used_.insert(key);
  YAML::Node n = child(key);
  if (!n.IsDefined() || n.IsNull()) {
    if (required) throw ConfigError(where(file_, node_) + ": " + key_path(key) + ": required section is missing");
    return YamlSection(YAML::Node(YAML::NodeType::Map), file_, key_path(key));
  }
  if (!n.IsMap()) fail(key, "expected a mapping of keys to values");
  return YamlSection(n, file_, key_path(key));
}

std::vector<YamlSection> YamlSection::sections(const std::string& key, bool required) {
  used_.insert(key);
  YAML::Node n = child(key);
  std::vector<YamlSection> out;
  if (!n.IsDefined() || n.IsNull()) {
    if (required) throw ConfigError(where(file_, node_) + ": " + key_path(key) + ": required list is missing");
    return out;
  }
  if (!n.IsSequence()) fail(key, "expected a list");
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string p = key_path(key) + "[" + std::to_string(i) + "]";
    if (!n[i].IsMap()) throw ConfigError(where(file_, n[i]) + ": " + p + ": expected a mapping of keys to values");
    out.emplace_back(n[i], file_, p);
  }
  return out;
}

std::string YamlSection::key_name(const YAML::Node& key) const {
  // `? [a, b] : 1` or `{x: 1}: 2` is valid YAML, and as<std::string>() on it throws yaml-cpp's own exception.
  if (!key.IsScalar()) {
    throw ConfigError(where(file_, key) + ": " + (path_.empty() ? std::string("document") : path_) +
                      ": a key must be a name, not a " + (key.IsMap() ? "mapping" : key.IsSequence() ? "list" : "null"));
  }
  return key.Scalar();
}

void YamlSection::finish() const {
  if (!node_.IsMap()) return;
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    const std::string k = key_name(it->first);
    if (!used_.count(k)) {
      throw ConfigError(where(file_, it->first) + ": " + key_path(k) + ": unknown key");
    }
  }
}

#define FD_INSTANTIATE(T)                                                       \
  template T YamlSection::require<T>(const std::string&, Range<T>);             \
  template T YamlSection::get<T>(const std::string&, T, Range<T>);              \
  template std::optional<T> YamlSection::optional<T>(const std::string&, Range<T>); \
  template std::vector<T> YamlSection::list<T>(const std::string&, Range<T>);
FD_INSTANTIATE(double)
FD_INSTANTIATE(int)
FD_INSTANTIATE(std::int64_t)
FD_INSTANTIATE(bool)
FD_INSTANTIATE(std::string)
#undef FD_INSTANTIATE

}  // namespace focusdepth
