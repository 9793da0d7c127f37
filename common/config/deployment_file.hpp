#pragma once
// A deployment file: one YAML whose top-level keys are sections, each read by the service or tool that owns it
// (`dds:`, `lens_control:`, `camera:`...). Loading it checks the top level only, so a misspelt section is an
// error naming the file at start-up, while each owner still rejects unknown keys inside its own section.
#include <string>
#include <vector>

#include "config/yaml_section.hpp"

namespace focusdepth {

// Every section a deployment may have: the one list. A module that adds a section adds its name here.
const std::vector<std::string>& deployment_sections();

// Loads `path`; throws ConfigError "FILE:LINE: NAME: unknown top-level section (known: ...)" for any other key.
// The returned root gives each owner its section: root.section("dds", true).
YamlSection load_deployment(const std::string& path);
YamlSection deployment_from_string(const std::string& text, const std::string& name = "<string>");

}  // namespace focusdepth
