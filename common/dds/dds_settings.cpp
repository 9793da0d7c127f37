#include "dds/dds_settings.hpp"

#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "program/log.hpp"

namespace focusdepth {
namespace {

const char* env(const char* name) {
  const char* v = std::getenv(name);
  return (v != nullptr && *v != '\0') ? v : nullptr;
}

// FOCUSDEPTH_DDS_SECURITY=off wins over everything, and says so: a process that silently joins unsecured would
// be refused by every secured peer with nothing in its own log to tell why.
void apply_security_environment(DdsSecurity& security) {
  if (const char* dir = env("FOCUSDEPTH_DDS_SECURITY_DIR")) {
    security.enabled = true;
    security.dir = dir;
  }
  const char* mode = env("FOCUSDEPTH_DDS_SECURITY");
  if (mode == nullptr) return;
  const std::string m(mode);
  if (m == "off") {
    if (security.enabled) {
      log_printf(LogLevel::warn,
                 "warning: DDS Security disabled by FOCUSDEPTH_DDS_SECURITY=off (development and tests only)");
    }
    security.enabled = false;
  } else if (m != "on") {
    throw ConfigError("environment FOCUSDEPTH_DDS_SECURITY: '" + m + "' is not on|off");
  }
}

DdsSecurity security_from_yaml(YamlSection& section) {
  DdsSecurity s;
  s.enabled = section.get<bool>("enabled", false);
  const std::string dir = section.get<std::string>("dir", "");
  s.identity = section.get<std::string>("identity", "");
  section.finish();
  if (s.enabled && dir.empty()) section.fail("dir", "required when enabled: the focusdepth-pki folder");
  if (!dir.empty()) {
    const std::filesystem::path base = std::filesystem::path(section.file()).parent_path();
    s.dir = std::filesystem::path(dir).is_absolute() ? dir : (base / dir).lexically_normal().string();
  }
  return s;
}

// FOCUSDEPTH_DDS_PROFILE / FOCUSDEPTH_DDS_DOMAIN win over the file, so a test can force a loopback profile.
void apply_environment(DdsSettings& s) {
  if (const char* p = env("FOCUSDEPTH_DDS_PROFILE")) {
    s.profile_file = p;
    s.participant_profile.clear();
  }
  if (const char* n = env("FOCUSDEPTH_DDS_PARTICIPANT_PROFILE")) s.participant_profile = n;
  if (const char* d = env("FOCUSDEPTH_DDS_DOMAIN")) {
    char* end = nullptr;
    const long v = std::strtol(d, &end, 10);
    if (*end != '\0' || v < 0 || v > 232) {
      throw ConfigError(std::string("environment FOCUSDEPTH_DDS_DOMAIN: '") + d + "' is not a domain id 0..232");
    }
    s.domain_id = static_cast<int>(v);
  }
  if (const char* n = env("FOCUSDEPTH_DDS_NAMING")) {
    const auto naming = parse_dds_naming(n);
    if (!naming) {
      throw ConfigError(std::string("environment FOCUSDEPTH_DDS_NAMING: '") + n + "' is not native or ros2");
    }
    s.naming = *naming;
  }
  if (const char* z = env("FOCUSDEPTH_DDS_ZERO_COPY")) {
    const std::string v(z);
    if (v != "on" && v != "off") {
      throw ConfigError("environment FOCUSDEPTH_DDS_ZERO_COPY: '" + v + "' is not on|off");
    }
    s.zero_copy = v == "on";
  }
  if (!std::filesystem::is_regular_file(s.profile_file)) {
    throw ConfigError("DDS profile file " + s.profile_file + ": not found");
  }
  apply_security_environment(s.security);
  // Data sharing hands the reader the writer's memory: no RTPS message, so nothing for DDS Security to sign or
  // encrypt, and Fast DDS 2.9 refuses data sharing on any topic the governance protects (ours protects all).
  if (s.zero_copy && s.security.enabled) {
    throw ConfigError("dds: zero_copy cannot be combined with DDS Security (" + s.security.dir +
                      "): data sharing bypasses the governance's protection; turn one of them off");
  }
}

}  // namespace

std::string DdsSettings::profile_name() const {
  if (!participant_profile.empty()) return participant_profile;
  return "focusdepth_" + std::filesystem::path(profile_file).stem().string();
}

DdsSettings DdsSettings::from_yaml(YamlSection& section) {
  DdsSettings s;
  const std::string file = section.require<std::string>("profile_file");
  const std::filesystem::path base = std::filesystem::path(section.file()).parent_path();
  s.profile_file = std::filesystem::path(file).is_absolute() ? file : (base / file).lexically_normal().string();
  s.participant_profile = section.get<std::string>("participant_profile", "");
  s.domain_id = section.get<int>("domain_id", s.domain_id, Range<int>{0, 232});
  YamlSection security = section.section("security");
  s.security = security_from_yaml(security);
  s.naming = *parse_dds_naming(section.choice("naming", {"native", "ros2"}, "native"));
  s.zero_copy = section.get<bool>("zero_copy", false);
  section.finish();
  if (!std::filesystem::is_regular_file(s.profile_file) && env("FOCUSDEPTH_DDS_PROFILE") == nullptr) {
    section.fail("profile_file", "file " + s.profile_file + " not found");
  }
  apply_environment(s);
  return s;
}

DdsSettings DdsSettings::from_environment(const std::string& default_profile_file) {
  DdsSettings s;
  s.profile_file = default_profile_file;
  apply_environment(s);
  return s;
}

}  // namespace focusdepth
