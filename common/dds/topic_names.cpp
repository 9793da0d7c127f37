#include "dds/topic_names.hpp"

#include <cctype>

namespace focusdepth {
namespace {
constexpr std::string_view kModule = "focusdepth::msg::";
constexpr std::string_view kRos2Module = "focusdepth::msg::dds_::";  // rosidl's DDS module of package.msg
constexpr std::string_view kRos2TopicPrefix = "rt/focusdepth/";      // "rt/" = a ROS topic (not a service)
}  // namespace

std::string snake_case(std::string_view camel) {
  std::string out;
  for (std::size_t i = 0; i < camel.size(); ++i) {
    const auto c = static_cast<unsigned char>(camel[i]);
    const bool after_lower = i > 0 && (std::islower(static_cast<unsigned char>(camel[i - 1])) ||
                                       std::isdigit(static_cast<unsigned char>(camel[i - 1])));
    if (std::isupper(c) && after_lower) out += '_';
    out += static_cast<char>(std::tolower(c));
  }
  return out;
}

TopicNames topic_names(const TopicSpec& spec, DdsNaming naming) {
  std::string_view type(spec.type);
  // Only focusdepth's own types are renamed: ROS 2's standard messages (topic::ros2_compat) have ROS 2 names already.
  if (naming == DdsNaming::native || type.substr(0, kModule.size()) != kModule) return {spec.name, spec.type};
  // Every spec's type is focusdepth::msg::<Type> (tests/unit/dds/test_topic_names.cpp holds the table to it).
  const std::string_view base = type.substr(type.rfind(':') + 1);
  return {std::string(kRos2TopicPrefix) + snake_case(base), std::string(kRos2Module) + std::string(base) + "_"};
}

std::optional<DdsNaming> parse_dds_naming(std::string_view text) {
  if (text == "native") return DdsNaming::native;
  if (text == "ros2") return DdsNaming::ros2;
  return std::nullopt;
}

const char* to_string(DdsNaming naming) { return naming == DdsNaming::ros2 ? "ros2" : "native"; }

}  // namespace focusdepth
