#pragma once
// The `dds:` section of a deployment file: which Fast DDS XML profile file, which participant profile in it,
// which domain. Pure config (no Fast DDS here), so tools can validate a deployment without DDS.
#include <string>

#include "config/yaml_section.hpp"
#include "dds/topic_names.hpp"

namespace focusdepth {

// `dds: security:` — DDS Security 1.1 (authentication, access control, encryption) from a focusdepth-pki folder.
struct DdsSecurity {
  bool enabled = false;
  std::string dir;       // absolute or relative to the working directory: identity_ca.pem, identities/NAME/, ...
  std::string identity;  // empty: the participant's own name (its role: depth_fit, focus_measure_0, record, ...)
};

struct DdsSettings {
  std::string profile_file;         // absolute, or relative to the process's working directory
  std::string participant_profile;  // empty: "focusdepth_" + the file's stem (local.xml -> focusdepth_local)
  int domain_id = 0;                // DDS domain, 0..232
  DdsSecurity security;
  DdsNaming naming = DdsNaming::native;  // topic/type names on the wire: native, or ROS 2's (topic_names.hpp)
  // Same-host FocalFrame by Fast DDS data sharing with loans (topic::local, local_frames.hpp), besides the
  // sequence topics, which stay for every other peer. Off: exactly the sequence topics, as without it.
  bool zero_copy = false;

  // The participant profile to use: participant_profile, or the name derived from the file.
  std::string profile_name() const;

  // Reads `profile_file` (resolved relative to the YAML file's folder), `participant_profile`, `domain_id`.
  // The environment may override: FOCUSDEPTH_DDS_PROFILE (a file; the profile name then follows that file unless
  // FOCUSDEPTH_DDS_PARTICIPANT_PROFILE is set) and FOCUSDEPTH_DDS_DOMAIN, so a test or an ECU can change
  // transport or domain without editing the deployment. Calls section.finish(); checks the file exists.
  // `security: {enabled, dir, identity}` (dir relative to the YAML file). FOCUSDEPTH_DDS_SECURITY=off turns
  // security off for the process (said on stderr: development and tests only); FOCUSDEPTH_DDS_SECURITY_DIR=DIR
  // turns it on with that folder (tools without a deployment, tests that give every process one PKI).
  // `naming` (native | ros2; FOCUSDEPTH_DDS_NAMING overrides) switches every topic to ROS 2's names.
  // `zero_copy` (FOCUSDEPTH_DDS_ZERO_COPY=on|off overrides); not with security on (ConfigError: data sharing
  // bypasses the governance's protection, so Fast DDS refuses it for protected topics).
  static DdsSettings from_yaml(YamlSection& section);
  // Defaults for tools run without a deployment: profile deploy/dds/local.xml of the source tree, or the env.
  static DdsSettings from_environment(const std::string& default_profile_file);
};

}  // namespace focusdepth
