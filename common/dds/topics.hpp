#pragma once
// The one place that names every topic, with its IDL type and its QoS. Every node and tool takes topic names and
// QoS from here (through TopicTraits and DdsParticipant), never from string literals of its own; idl/README.md
// gives the same table with the reasons. Pure data: no Fast DDS header, so any module may read it.
#include <array>
#include <cstdint>

namespace focusdepth {

enum class Reliability : std::uint8_t { reliable, best_effort };
// transient_local: a late-joining reader gets the writer's last `history_depth` samples (per instance).
enum class Durability : std::uint8_t { volatile_local, transient_local };

struct TopicSpec {
  const char* name;          // DDS topic name
  const char* type;          // registered type name = the IDL's scoped name, as fastddsgen spells it
  Reliability reliability;
  Durability durability;
  int history_depth;         // KEEP_LAST depth, on writer and reader (per instance on keyed topics)
  int extra_samples;         // reader resource_limits().extra_samples, for bursts (docs/platform-notes.md)
  int deadline_ms;           // 0 = none; else offered (writer) = requested (reader) period
  int liveliness_lease_ms;   // 0 = infinite; else AUTOMATIC liveliness with this lease
  bool keyed;                // the IDL type has @key members
  // Fast DDS data sharing forced on (writer's pool in /dev/shm, loans): only a same-host peer can match. Every
  // other topic has it off (qos.cpp says why).
  bool data_sharing = false;
  // Reliable writers only: how often the writer asks for acknowledgments while some are outstanding (it is quiet
  // when all are in). A reader acknowledges only when asked, so this bounds how soon a writer learns its samples
  // arrived: what a writer that waits for acknowledgments (FocusMeasure's backpressure) waits for.
  int heartbeat_ms = 50;
};

namespace topic {
// A lens command is acted on once and answered by a LensState; a few in flight at most.
inline constexpr TopicSpec kLensCommand{"focusdepth/LensCommand", "focusdepth::msg::LensCommand",
                                        Reliability::reliable, Durability::volatile_local, 8, 0, 0, 0, false};
// Transient local: a reader whose match the writer has not seen yet (discovery is asymmetric) still gets the
// answer to a command it just sent, and a late joiner learns the lens's latest state.
inline constexpr TopicSpec kLensState{"focusdepth/LensState", "focusdepth::msg::LensState",
                                      Reliability::reliable, Durability::transient_local, 8, 0, 0, 2000, false};
// A reader that starts late must still learn the plan of the sweep in progress.
inline constexpr TopicSpec kSweepInfo{"focusdepth/SweepInfo", "focusdepth::msg::SweepInfo",
                                      Reliability::reliable, Durability::transient_local, 4, 0, 0, 0, false};
// Frames come in bursts of one sweep; depth 8 plus extra samples rides out a slow worker's hiccup. The finite
// lease is also what keeps the worker filter on the reader side: Fast DDS 2.9.1 filters writer-side only for
// writers with infinite liveliness, and there a filtered reader received nothing (fragmented samples, two
// filtered readers: measured in tests/unit/dds, matches Fast-DDS issue 6017).
inline constexpr TopicSpec kFocalFrame{"focusdepth/FocalFrame", "focusdepth::msg::FocalFrame",
                                       Reliability::reliable, Durability::volatile_local, 8, 8, 0, 2000, false};
// depth_fit takes the measures of a sweep as they come from every worker; it accumulates each at once. A worker
// waits for acknowledgments every half history (focus_measure_node.cpp): with the 50 ms heartbeat of the other
// topics that capped a worker at 8 measures per 50 ms, 160 frames/s (measured; docs/performance.md "Heartbeat").
inline constexpr TopicSpec kFocusMeasure{"focusdepth/FocusMeasure",
                                         "focusdepth::msg::FocusMeasure",
                                         Reliability::reliable,
                                         Durability::volatile_local,
                                         16,
                                         8,
                                         0,
                                         0,
                                         false,
                                         false,
                                         2};
// One instance per worker (@key worker_id); the lease lets acquisition drop a worker that died.
inline constexpr TopicSpec kWorkerStatus{"focusdepth/WorkerStatus", "focusdepth::msg::WorkerStatus",
                                         Reliability::reliable, Durability::volatile_local, 1, 0, 1000, 1500, true};
// Only the newest map matters; the deadline and the lease tell brake_monitor that depth went stale.
inline constexpr TopicSpec kDepthMap{"focusdepth/DepthMap", "focusdepth::msg::DepthMap",
                                     Reliability::reliable, Durability::volatile_local, 2, 2, 500, 1000, false};
// Sampled state at a high rate: the newest value beats a retransmitted old one. Written by the vehicle's side
// (a CAN gateway, Autoware's velocity status), whose writers offer no deadline: a reader requesting one would never
// match them, so none is requested; brake_monitor has its own staleness timeout (vehicle_timeout_s).
inline constexpr TopicSpec kVehicleState{"focusdepth/VehicleState", "focusdepth::msg::VehicleState",
                                         Reliability::best_effort, Durability::volatile_local, 1, 0, 0, 0, false};
// Safety output: reliable, a late joiner sees the current decision, and silence is detectable.
inline constexpr TopicSpec kBrakeDecision{"focusdepth/BrakeDecision", "focusdepth::msg::BrakeDecision",
                                          Reliability::reliable, Durability::transient_local, 4, 0, 500, 1000, false};
// One instance per (service, instance); heartbeat about once a second.
inline constexpr TopicSpec kServiceHealth{"focusdepth/ServiceHealth", "focusdepth::msg::ServiceHealth",
                                          Reliability::reliable, Durability::transient_local, 1, 0, 3000, 3000, true};

inline constexpr std::array<const TopicSpec*, 10> kAll{
    &kLensCommand, &kLensState,     &kSweepInfo, &kFocalFrame,    &kFocusMeasure,
    &kWorkerStatus, &kDepthMap,     &kVehicleState, &kBrakeDecision, &kServiceHealth};
// ROS 2's standard messages (idl/ros2_compat/sensor_msgs.idl): a REP 118 view of DepthMap for rviz and Foxglove,
// published by `focusdepth depth-image`. Their names are ROS 2's in either naming (rt/<topic>, <pkg>::msg::dds_::
// <Type>_), and their QoS is what a ROS 2 subscriber requests by default: reliable, volatile, nothing else.
namespace ros2_compat {
inline constexpr TopicSpec kDepthImage{"rt/focusdepth/depth/image", "sensor_msgs::msg::dds_::Image_",
                                       Reliability::reliable, Durability::volatile_local, 2, 0, 0, 0, false};
inline constexpr TopicSpec kDepthCameraInfo{"rt/focusdepth/depth/camera_info", "sensor_msgs::msg::dds_::CameraInfo_",
                                            Reliability::reliable, Durability::volatile_local, 2, 0, 0, 0, false};
inline constexpr std::array<const TopicSpec*, 2> kAll{&kDepthImage, &kDepthCameraInfo};
}  // namespace ros2_compat
// Same-host zero-copy (dds: zero_copy; idl/focusdepth_local.idl): not in kAll, not part of the interface that other
// DDS implementations, ROS 2 and recordings see. FocalFrameLocal goes to one worker per topic, `name`/<worker_id>
// (a data-sharing reader reads the writer's pool directly: no content filter), as FocalFrame's QoS. The
// readiness echo is small and sent again with every WorkerStatus, so the newest per worker is enough.
namespace local {
inline constexpr TopicSpec kFocalFrame{"focusdepth/local/FocalFrame",
                                       "focusdepth::msg::FocalFrameLocal",
                                       Reliability::reliable,
                                       Durability::volatile_local,
                                       8,
                                       8,
                                       0,
                                       0,
                                       false,
                                       true};
inline constexpr TopicSpec kFrameReady{"focusdepth/local/FrameReady",
                                       "focusdepth::msg::LocalFrameReady",
                                       Reliability::reliable,
                                       Durability::volatile_local,
                                       1,
                                       0,
                                       0,
                                       0,
                                       true};
inline constexpr std::array<const TopicSpec*, 2> kAll{&kFocalFrame, &kFrameReady};
}  // namespace local
}  // namespace topic

}  // namespace focusdepth
