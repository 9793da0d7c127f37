#include "dds/worker_filter.hpp"

#include <charconv>
#include <cstring>
#include <string_view>

#include "dds/topic_names.hpp"

namespace focusdepth {
namespace {
using eprosima::fastrtps::types::ReturnCode_t;

// RTPS encapsulation identifier (first two octets): 00 00 = CDR big-endian, 00 01 = CDR little-endian.
constexpr std::uint8_t kCdrBe = 0x00;
constexpr std::uint8_t kCdrLe = 0x01;
constexpr std::uint32_t kHeaderSize = 4;

// FocalFrame under either naming (topic_names.hpp): the wire layout, and so the filter, is the same.
bool is_focal_frame_type(const char* type_name) {
  if (type_name == nullptr) return false;
  for (const DdsNaming naming : {DdsNaming::native, DdsNaming::ros2}) {
    if (topic_names(topic::kFocalFrame, naming).type == type_name) return true;
  }
  return false;
}
}  // namespace

std::optional<std::uint32_t> focal_frame_worker_id(const std::uint8_t* data, std::uint32_t length) {
  if (data == nullptr || length < kHeaderSize + 4 || data[0] != 0x00) return std::nullopt;
  const std::uint8_t* v = data + kHeaderSize;
  switch (data[1]) {
    case kCdrLe:
      return std::uint32_t{v[0]} | std::uint32_t{v[1]} << 8 | std::uint32_t{v[2]} << 16 | std::uint32_t{v[3]} << 24;
    case kCdrBe:
      return std::uint32_t{v[3]} | std::uint32_t{v[2]} << 8 | std::uint32_t{v[1]} << 16 | std::uint32_t{v[0]} << 24;
    default:
      return std::nullopt;
  }
}

bool WorkerIdFilter::evaluate(const SerializedPayload& payload, const FilterSampleInfo&, const GUID_t&) const {
  const auto id = focal_frame_worker_id(payload.data, payload.length);
  return id && *id == worker_id_;
}

std::optional<std::uint32_t> WorkerIdFilterFactory::parse_worker_id(const char* text) {
  if (text == nullptr) return std::nullopt;
  const std::string_view s(text);
  std::uint32_t value = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  if (ec != std::errc() || end != s.data() + s.size() || s.empty()) return std::nullopt;
  return value;
}

ReturnCode_t WorkerIdFilterFactory::create_content_filter(const char* filter_class_name, const char* type_name,
                                                          const eprosima::fastdds::dds::TopicDataType*,
                                                          const char* filter_expression,
                                                          const ParameterSeq& filter_parameters,
                                                          eprosima::fastdds::dds::IContentFilter*& filter_instance) {
  if (filter_class_name == nullptr || std::strcmp(filter_class_name, kWorkerFilterClass) != 0 ||
      !is_focal_frame_type(type_name)) {
    return ReturnCode_t::RETCODE_BAD_PARAMETER;
  }
  if (filter_parameters.length() != 1) return ReturnCode_t::RETCODE_BAD_PARAMETER;
  const auto id = parse_worker_id(filter_parameters[0]);
  if (!id) return ReturnCode_t::RETCODE_BAD_PARAMETER;
  // A null expression means "same filter, new parameters" (DDS set_expression_parameters).
  if (filter_expression == nullptr) {
    auto* existing = dynamic_cast<WorkerIdFilter*>(filter_instance);
    if (existing == nullptr) return ReturnCode_t::RETCODE_BAD_PARAMETER;
    existing->set_worker_id(*id);
    return ReturnCode_t::RETCODE_OK;
  }
  if (std::strcmp(filter_expression, kWorkerFilterExpression) != 0) return ReturnCode_t::RETCODE_BAD_PARAMETER;
  delete dynamic_cast<WorkerIdFilter*>(filter_instance);
  filter_instance = new WorkerIdFilter(*id);
  return ReturnCode_t::RETCODE_OK;
}

ReturnCode_t WorkerIdFilterFactory::delete_content_filter(const char* filter_class_name,
                                                          eprosima::fastdds::dds::IContentFilter* filter_instance) {
  if (filter_class_name == nullptr || std::strcmp(filter_class_name, kWorkerFilterClass) != 0) {
    return ReturnCode_t::RETCODE_BAD_PARAMETER;
  }
  delete dynamic_cast<WorkerIdFilter*>(filter_instance);
  return ReturnCode_t::RETCODE_OK;
}

WorkerIdFilterFactory& WorkerIdFilterFactory::instance() {
  static WorkerIdFilterFactory factory;
  return factory;
}

}  // namespace focusdepth
