#pragma once
// Routes each FocalFrame to one focus worker. The built-in SQL filter deserialises every sample (~10 ms per
// image, docs/platform-notes.md); this one reads the 4-byte worker_id at its fixed place in the serialized sample. It
// is registered on every participant (DdsParticipant does it), so either side may evaluate it; FocalFrame's QoS keeps
// it on the reader side (see topics.hpp: writer-side filtering lost every sample in Fast DDS 2.9.1).
#include <cstdint>
#include <optional>

#include <fastdds/dds/topic/IContentFilterFactory.hpp>

namespace focusdepth {

// The worker_id of a serialized FocalFrame (CDR, either endianness), or nullopt when the payload is too short or
// not plain CDR. worker_id is the IDL's first member: right after the 4-byte encapsulation header.
std::optional<std::uint32_t> focal_frame_worker_id(const std::uint8_t* data, std::uint32_t length);

class WorkerIdFilter final : public eprosima::fastdds::dds::IContentFilter {
 public:
  explicit WorkerIdFilter(std::uint32_t worker_id) : worker_id_(worker_id) {}
  bool evaluate(const SerializedPayload& payload, const FilterSampleInfo& info,
                const GUID_t& reader_guid) const override;
  std::uint32_t worker_id() const { return worker_id_; }
  void set_worker_id(std::uint32_t id) { worker_id_ = id; }

 private:
  std::uint32_t worker_id_;
};

// Filter class kWorkerFilterClass, expression kWorkerFilterExpression, one parameter: the worker id in decimal.
class WorkerIdFilterFactory : public eprosima::fastdds::dds::IContentFilterFactory {
 public:
  static constexpr const char* kWorkerFilterClass = "FOCUSDEPTH_WORKER_ID";
  static constexpr const char* kWorkerFilterExpression = "worker_id = %0";

  ReturnCode_t create_content_filter(const char* filter_class_name, const char* type_name,
                                     const eprosima::fastdds::dds::TopicDataType* data_type,
                                     const char* filter_expression, const ParameterSeq& filter_parameters,
                                     eprosima::fastdds::dds::IContentFilter*& filter_instance) override;
  ReturnCode_t delete_content_filter(const char* filter_class_name,
                                     eprosima::fastdds::dds::IContentFilter* filter_instance) override;

  // One factory serves every participant of the process; it is stateless apart from the filters it made.
  static WorkerIdFilterFactory& instance();

  // Parses the filter parameter: a decimal unsigned 32-bit integer, nothing else.
  static std::optional<std::uint32_t> parse_worker_id(const char* text);
};

}  // namespace focusdepth
