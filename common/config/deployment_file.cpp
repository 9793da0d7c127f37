#include "config/deployment_file.hpp"

#include <algorithm>

namespace focusdepth {
namespace {

YamlSection checked(YamlSection root) {
  const auto& known = deployment_sections();
  for (const auto& entry : root.node()) {
    const std::string key = root.key_name(entry.first);
    if (std::find(known.begin(), known.end(), key) != known.end()) continue;
    std::string list;
    for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
    // The key's own line (YamlSection::fail would point at its value, which may start a line later).
    throw ConfigError(root.file() + ":" + std::to_string(entry.first.Mark().line + 1) + ": " + key +
                      ": unknown top-level section (known: " + list + ")");
  }
  return root;
}

}  // namespace

const std::vector<std::string>& deployment_sections() {
  static const std::vector<std::string> sections{
      "acquisition", "brake_monitor", "camera", "dds", "depth", "depth_fit", "focus",
      "focus_measure", "lens_control", "optics", "scene", "sweep"};
  return sections;
}

YamlSection load_deployment(const std::string& path) { return checked(YamlSection::load_file(path)); }

YamlSection deployment_from_string(const std::string& text, const std::string& name) {
  return checked(YamlSection::from_string(text, name));
}

}  // namespace focusdepth
