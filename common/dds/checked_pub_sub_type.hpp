#pragma once
// A generated TopicDataType whose deserialize cannot throw. fastddsgen's deserialize catches only Fast CDR's
// NotEnoughMemoryException: a payload with a bad encapsulation header (BadParamException), found by
// tests/fuzz on every topic, escaped into Fast DDS's reader and terminated the service. Here any Fast CDR
// exception, or an allocation a corrupt sequence length asks for, makes deserialize return false, and Fast DDS drops
// the sample as it does any it cannot deserialize.
#include <new>

#include <fastcdr/exceptions/Exception.h>
#include <fastdds/rtps/common/SerializedPayload.h>

namespace focusdepth {

template <class Generated>
class CheckedPubSubType : public Generated {
 public:
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    try {
      return Generated::deserialize(payload, data);
    } catch (const eprosima::fastcdr::exception::Exception&) {
      return false;
    } catch (const std::bad_alloc&) {
      return false;
    }
  }
};

}  // namespace focusdepth
