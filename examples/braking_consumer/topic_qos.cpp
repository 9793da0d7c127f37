#include "topic_qos.hpp"

#include <fastdds/dds/subscriber/Subscriber.hpp>

namespace fdds = eprosima::fastdds::dds;

namespace {
eprosima::fastrtps::Duration_t from_ms(int ms) { return {ms / 1000, static_cast<std::uint32_t>(ms % 1000) * 1000000u}; }
}  // namespace

fdds::DataReaderQos reader_qos(const focusdepth::TopicSpec& spec) {
  fdds::DataReaderQos q = fdds::DATAREADER_QOS_DEFAULT;
  q.reliability().kind = spec.reliability == focusdepth::Reliability::reliable ? fdds::RELIABLE_RELIABILITY_QOS
                                                                              : fdds::BEST_EFFORT_RELIABILITY_QOS;
  q.durability().kind = spec.durability == focusdepth::Durability::transient_local
                            ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS
                            : fdds::VOLATILE_DURABILITY_QOS;
  q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = spec.history_depth;
  // Bounded pools: Fast DDS's defaults would preallocate 100 samples of 2.4 MB for DepthMap.
  q.resource_limits().max_instances = spec.keyed ? 64 : 1;
  q.resource_limits().max_samples_per_instance = spec.history_depth;
  q.resource_limits().max_samples = spec.history_depth * q.resource_limits().max_instances;
  q.resource_limits().allocated_samples = spec.history_depth;
  q.resource_limits().extra_samples = spec.extra_samples;
  q.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  // As the project's readers: no data sharing (a late data-sharing match misses samples: docs/platform-notes.md).
  q.data_sharing().off();
  if (spec.deadline_ms > 0) q.deadline().period = from_ms(spec.deadline_ms);
  if (spec.liveliness_lease_ms > 0) {
    q.liveliness().kind = fdds::AUTOMATIC_LIVELINESS_QOS;
    q.liveliness().lease_duration = from_ms(spec.liveliness_lease_ms);
    q.liveliness().announcement_period = from_ms(spec.liveliness_lease_ms / 3);
  }
  return q;
}
