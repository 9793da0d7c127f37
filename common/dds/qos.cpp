#include "dds/qos.hpp"

namespace focusdepth {
namespace {

namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::Duration_t;

// Keyed topics hold one instance per worker or service; 64 is far above any deployment we plan.
constexpr int kMaxInstances = 64;

Duration_t from_ms(int ms) { return Duration_t(ms / 1000, static_cast<std::uint32_t>(ms % 1000) * 1000000u); }

// The parts both endpoint kinds share (DataWriterQos and DataReaderQos have the same member names).
template <class Qos>
void apply_common(const TopicSpec& spec, Qos& q) {
  q.reliability().kind = spec.reliability == Reliability::reliable ? dds::RELIABLE_RELIABILITY_QOS
                                                                  : dds::BEST_EFFORT_RELIABILITY_QOS;
  q.durability().kind = spec.durability == Durability::transient_local ? dds::TRANSIENT_LOCAL_DURABILITY_QOS
                                                                      : dds::VOLATILE_DURABILITY_QOS;
  q.history().kind = dds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = spec.history_depth;
  // Bound the sample pools: the default (5000 samples, 100 preallocated) would reserve gigabytes for 1.3 MB frames.
  const int instances = spec.keyed ? kMaxInstances : 1;
  q.resource_limits().max_instances = instances;
  q.resource_limits().max_samples_per_instance = spec.history_depth;
  q.resource_limits().max_samples = spec.history_depth * instances;
  q.resource_limits().allocated_samples = spec.history_depth;
  if (spec.deadline_ms > 0) q.deadline().period = from_ms(spec.deadline_ms);
  if (spec.liveliness_lease_ms > 0) {
    q.liveliness().kind = dds::AUTOMATIC_LIVELINESS_QOS;
    q.liveliness().lease_duration = from_ms(spec.liveliness_lease_ms);
    q.liveliness().announcement_period = from_ms(spec.liveliness_lease_ms / 3);
  }
  q.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  // No data sharing but where a spec forces it (topic::local, whose senders handle late joiners themselves:
  // local_frames.hpp): discovery is asymmetric, and a data-sharing reader that matches after the writer already
  // matched it starts at the pool's current end, silently missing what was written in between (measured: a whole
  // burst of frames lost). The shared-memory transport (local.xml) repairs that like any reliable RTPS path.
  // Forced on rather than automatic: a peer that cannot share memory (another host) must not match at all, so
  // that it never receives full-size plain samples over the network.
  if (spec.data_sharing) {
    q.data_sharing().on("");
  } else {
    q.data_sharing().off();
  }
}

}  // namespace

dds::DataWriterQos writer_qos(const TopicSpec& spec, dds::DataWriterQos base) {
  apply_common(spec, base);
  if (spec.reliability == Reliability::reliable) {
    // Heartbeat often, so a lost fragment of a frame is repaired within the sweep, not after the default 3 s.
    base.reliable_writer_qos().times.heartbeatPeriod = from_ms(spec.heartbeat_ms);
  }
  // A loan is taken from the pool beyond the history: room for a burst's loans without waiting for a release.
  if (spec.data_sharing) base.resource_limits().extra_samples = spec.extra_samples;
  return base;
}

dds::DataReaderQos reader_qos(const TopicSpec& spec, dds::DataReaderQos base) {
  apply_common(spec, base);
  base.resource_limits().extra_samples = spec.extra_samples;
  return base;
}

}  // namespace focusdepth
