#pragma once
// A topic's samples as their serialized CDR bytes, for the tools that store and resend them untouched (record
// --mcap, replay --mcap): what is recorded is what was on the wire, and what is replayed is what was recorded.
#include <algorithm>
#include <cstdint>
#include <functional>
#include <vector>

#include <fastdds/dds/topic/TopicDataType.hpp>

#include "dds/topic_traits.hpp"

namespace focusdepth {

// A sample as its serialized bytes (encapsulation header included: MCAP's `cdr` encoding starts with it).
struct RawSample {
  std::vector<unsigned char> bytes;
};

// Registered under the real type's name and key kind (a keyless reader would not match a keyed writer); the key,
// when Fast DDS needs it, is computed by the generated type from a decoded copy.
template <class Msg>
class RawCdrType : public eprosima::fastdds::dds::TopicDataType {
 public:
  RawCdrType() {
    setName(real_.getName());
    m_typeSize = real_.m_typeSize;
    m_isGetKeyDefined = real_.m_isGetKeyDefined;
  }
  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override {
    const auto& bytes = static_cast<RawSample*>(data)->bytes;
    if (payload->max_size < bytes.size()) return false;
    std::copy(bytes.begin(), bytes.end(), payload->data);
    payload->length = static_cast<std::uint32_t>(bytes.size());
    return true;
  }
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    static_cast<RawSample*>(data)->bytes.assign(payload->data, payload->data + payload->length);
    return true;
  }
  std::function<std::uint32_t()> getSerializedSizeProvider(void* data) override {
    const auto size = static_cast<std::uint32_t>(static_cast<RawSample*>(data)->bytes.size());
    return [size] { return size; };
  }
  void* createData() override { return new RawSample(); }
  void deleteData(void* data) override { delete static_cast<RawSample*>(data); }
  bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle, bool force_md5) override {
    Msg msg;
    return decode(static_cast<RawSample*>(data)->bytes, msg) && real_.getKey(&msg, handle, force_md5);
  }

  // The generated type's decoding of recorded bytes (false for bytes it cannot read).
  static bool decode(const std::vector<unsigned char>& bytes, Msg& out) {
    eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(bytes.size()));
    std::copy(bytes.begin(), bytes.end(), payload.data);
    payload.length = static_cast<std::uint32_t>(bytes.size());
    typename TopicTraits<Msg>::PubSubType real;
    try {
      return real.deserialize(&payload, &out);
    } catch (...) {  // fastcdr throws on truncated input
      return false;
    }
  }

 private:
  typename TopicTraits<Msg>::PubSubType real_;
};

}  // namespace focusdepth
