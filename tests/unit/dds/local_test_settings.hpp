#pragma once
// DDS settings for in-process tests: a profile of deploy/dds/ (the same-host one by default), and a domain of this process's own, because shared
// memory crosses the network namespaces that keep parallel test runs apart.
#include <unistd.h>

#include <string>

#include <fastrtps/xmlparser/XMLProfileManager.h>

#include "dds/dds_settings.hpp"

namespace focusdepth {

// Participants of one process would otherwise talk intraprocess; these tests are about the transports (shared
// memory, data sharing, UDP) that separate processes use. Set before any participant exists (static init).
inline const bool kIntraprocessOff = [] {
  eprosima::fastrtps::LibrarySettingsAttributes settings;
  settings.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
  eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(settings);
  return true;
}();

inline DdsSettings local_test_settings(const std::string& profile = "local.xml") {
  DdsSettings s;
  s.profile_file = std::string(FOCUSDEPTH_SOURCE_DIR) + "/deploy/dds/" + profile;
  s.domain_id = 100 + static_cast<int>(getpid() % 120);
  return s;
}

}  // namespace focusdepth
