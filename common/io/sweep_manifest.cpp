#include "io/sweep_manifest.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <sstream>

#include "config/config_error.hpp"
#include "config/yaml_section.hpp"
#include "io/atomic_output.hpp"

namespace fs = std::filesystem;

namespace focusdepth {
namespace {

constexpr std::size_t kMinFrames = 3;

std::string frame_words(std::size_t position, const std::string& file) {
  return "frame " + std::to_string(position + 1) + (file.empty() ? "" : " (" + file + ")");
}

// Checks the relations between frames. `fail(position, message)` throws with the frame's location.
template <class Fail>
void check_frames(const std::vector<SweepFrame>& frames, const std::string& where, Fail fail) {
  if (frames.size() < kMinFrames)
    throw ConfigError(where + ": frames: a sweep needs at least " + std::to_string(kMinFrames) + " frames, got " +
                      std::to_string(frames.size()));
  std::map<int, std::size_t> by_index;
  std::size_t with_distance = 0;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const auto& f = frames[i];
    if (f.file.empty()) fail(i, "file", "is empty");
    if (f.index < 1) fail(i, "index", "must be a positive integer, got " + std::to_string(f.index));
    auto [it, fresh] = by_index.emplace(f.index, i);
    if (!fresh)
      fail(i, "index", "duplicate index " + std::to_string(f.index) + ", also used by " +
                           frame_words(it->second, frames[it->second].file));
    if (f.focus_distance_m) {
      ++with_distance;
      if (!(std::isfinite(*f.focus_distance_m) && *f.focus_distance_m > 0))
        fail(i, "focus_distance_m", "must be a positive finite distance in metres");
    }
  }
  const auto with_stamp = static_cast<std::size_t>(
      std::count_if(frames.begin(), frames.end(), [](const SweepFrame& f) { return f.stamp_ns.has_value(); }));
  for (std::size_t i = 0; i < frames.size(); ++i) {
    if (frames[i].stamp_ns && *frames[i].stamp_ns < 0) fail(i, "stamp_ns", "must not be negative");
    if (with_stamp != 0 && !frames[i].stamp_ns)
      fail(i, "stamp_ns", "missing, but other frames have one (give it for every frame or for none)");
  }
  if (with_stamp != 0) {  // frames are taken in sweep order
    std::optional<std::size_t> prev;
    for (const auto& [index, pos] : by_index) {
      if (prev && *frames[pos].stamp_ns < *frames[*prev].stamp_ns)
        fail(pos, "stamp_ns", "is earlier than the previous frame's (" + frame_words(*prev, frames[*prev].file) +
                                  "): stamps must not decrease along the sweep");
      prev = pos;
    }
  }
  if (with_distance != 0 && with_distance != frames.size()) {
    for (std::size_t i = 0; i < frames.size(); ++i)
      if (!frames[i].focus_distance_m)
        fail(i, "focus_distance_m", "missing, but other frames have one (give it for every frame or for none)");
  }
  if (with_distance == 0) return;
  // Sweep order is ascending index: distances must be strictly monotonic along it.
  std::vector<std::size_t> order;
  for (const auto& [index, pos] : by_index) order.push_back(pos);
  std::map<double, std::size_t> seen;
  for (std::size_t k = 0; k < order.size(); ++k) {
    const std::size_t i = order[k];
    const double d = *frames[i].focus_distance_m;
    auto [it, fresh] = seen.emplace(d, i);
    if (!fresh) {
      std::ostringstream m;
      m << "duplicate focus distance " << d << " m, also at " << frame_words(it->second, frames[it->second].file);
      fail(i, "focus_distance_m", m.str());
    }
  }
  const double first = *frames[order[0]].focus_distance_m, second = *frames[order[1]].focus_distance_m;
  const bool rising = second > first;
  for (std::size_t k = 1; k < order.size(); ++k) {
    const double prev = *frames[order[k - 1]].focus_distance_m, cur = *frames[order[k]].focus_distance_m;
    if ((cur > prev) != rising) {
      std::ostringstream m;
      m << "focus distance " << cur << " m breaks the " << (rising ? "rising" : "falling")
        << " order of the sweep (previous frame, " << frame_words(order[k - 1], frames[order[k - 1]].file) << ", is at "
        << prev << " m)";
      fail(order[k], "focus_distance_m", m.str());
    }
  }
}

}  // namespace

SweepManifest SweepManifest::load(const std::string& path) {
  YamlSection root = YamlSection::load_file(path);
  SweepManifest m;
  m.path = path;
  std::vector<YamlSection> sections = root.sections("frames", true);
  for (std::size_t i = 0; i < sections.size(); ++i) {
    YamlSection& s = sections[i];
    SweepFrame f;
    try {
      f.file = s.require<std::string>("file");
      f.index = s.require<int>("index", Range<int>{1, std::numeric_limits<int>::max()});
      f.focus_distance_m = s.optional<double>("focus_distance_m", Range<double>{std::numeric_limits<double>::min()});
      f.stamp_ns = s.optional<std::int64_t>("stamp_ns", Range<std::int64_t>{0});
      s.finish();
    } catch (const ConfigError& e) {
      throw ConfigError(std::string(e.what()) + " [" + frame_words(i, f.file) + "]");
    }
    m.frames.push_back(std::move(f));
  }
  if (root.has("optics")) {
    YamlSection o = root.section("optics");
    m.optics = OpticsParams::from_yaml(o);
  }
  root.finish();

  check_frames(m.frames, path, [&](std::size_t i, const std::string& key, const std::string& msg) {
    sections[i].fail(key, msg + " [" + frame_words(i, m.frames[i].file) + "]");
  });
  std::stable_sort(m.frames.begin(), m.frames.end(),
                   [](const SweepFrame& a, const SweepFrame& b) { return a.index < b.index; });
  for (std::size_t i = 0; i < m.frames.size(); ++i) {
    std::error_code ec;
    if (!fs::is_regular_file(m.frame_path(i), ec))
      throw InputError(path + ": frame with index " + std::to_string(m.frames[i].index) + " (" + m.frames[i].file +
                       "): file " + m.frame_path(i) + " does not exist");
  }
  return m;
}

void SweepManifest::validate() const {
  const std::string where = path.empty() ? std::string("<sweep>") : path;
  check_frames(frames, where, [&](std::size_t i, const std::string& key, const std::string& msg) {
    throw ConfigError(where + ": frames[" + std::to_string(i) + "]." + key + ": " + msg + " [" +
                      frame_words(i, frames[i].file) + "]");
  });
}

void SweepManifest::save(const std::string& out_path) const {
  validate();
  YAML::Emitter out;
  out.SetDoublePrecision(12);
  out << YAML::Comment("focusdepth sweep manifest: frames in sweep order, files relative to this folder");
  out << YAML::BeginMap << YAML::Key << "frames" << YAML::Value << YAML::BeginSeq;
  for (const auto& f : frames) {
    out << YAML::Flow << YAML::BeginMap << YAML::Key << "file" << YAML::Value << f.file << YAML::Key << "index"
        << YAML::Value << f.index;
    if (f.focus_distance_m) out << YAML::Key << "focus_distance_m" << YAML::Value << *f.focus_distance_m;
    if (f.stamp_ns) out << YAML::Key << "stamp_ns" << YAML::Value << *f.stamp_ns;
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
  if (optics) {
    out << YAML::Key << "optics" << YAML::Value;
    optics->write_yaml(out);
  }
  out << YAML::EndMap;
  if (!out.good()) throw std::runtime_error(out_path + ": YAML emitter failed: " + out.GetLastError());
  write_file_atomically(out_path, std::string(out.c_str()) + "\n");
}

std::string SweepManifest::frame_path(std::size_t i) const {
  const fs::path file(frames.at(i).file);
  if (file.is_absolute()) return file.string();
  const fs::path folder = fs::path(path).parent_path();
  return (folder.empty() ? file : folder / file).string();
}

std::string SweepManifest::frame_label(std::size_t i) const { return frame_words(i, frames.at(i).file); }

bool SweepManifest::has_distances() const {
  return !frames.empty() &&
         std::all_of(frames.begin(), frames.end(), [](const SweepFrame& f) { return f.focus_distance_m.has_value(); });
}

std::vector<double> SweepManifest::distances_m() const {
  std::vector<double> d;
  if (!has_distances()) return d;
  for (const auto& f : frames) d.push_back(*f.focus_distance_m);
  return d;
}

bool SweepManifest::has_stamps() const {
  return !frames.empty() &&
         std::all_of(frames.begin(), frames.end(), [](const SweepFrame& f) { return f.stamp_ns.has_value(); });
}

std::vector<std::int64_t> SweepManifest::stamps_ns() const {
  std::vector<std::int64_t> t;
  if (!has_stamps()) return t;
  for (const auto& f : frames) t.push_back(*f.stamp_ns);
  return t;
}

}  // namespace focusdepth
