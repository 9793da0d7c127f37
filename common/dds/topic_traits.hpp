#pragma once
// Binds each generated message type to its topic, so that DdsParticipant::make_writer<msg::X>() needs no names.
// A message type without a specialisation here does not compile as a topic.
#include <focusdepthPubSubTypes.h>
#include <focusdepth_localPubSubTypes.h>

#include "dds/checked_pub_sub_type.hpp"
#include "dds/topics.hpp"

namespace focusdepth {

template <class Msg>
struct TopicTraits;

#define FOCUSDEPTH_TOPIC_TRAITS(TYPE, SPEC)                        \
  template <>                                                      \
  struct TopicTraits<msg::TYPE> {                                  \
    using PubSubType = CheckedPubSubType<msg::TYPE##PubSubType>;   \
    static constexpr const TopicSpec& spec = topic::SPEC;          \
  }

FOCUSDEPTH_TOPIC_TRAITS(LensCommand, kLensCommand);
FOCUSDEPTH_TOPIC_TRAITS(LensState, kLensState);
FOCUSDEPTH_TOPIC_TRAITS(SweepInfo, kSweepInfo);
FOCUSDEPTH_TOPIC_TRAITS(FocalFrame, kFocalFrame);
FOCUSDEPTH_TOPIC_TRAITS(FocusMeasure, kFocusMeasure);
FOCUSDEPTH_TOPIC_TRAITS(WorkerStatus, kWorkerStatus);
FOCUSDEPTH_TOPIC_TRAITS(DepthMap, kDepthMap);
FOCUSDEPTH_TOPIC_TRAITS(VehicleState, kVehicleState);
FOCUSDEPTH_TOPIC_TRAITS(BrakeDecision, kBrakeDecision);
FOCUSDEPTH_TOPIC_TRAITS(ServiceHealth, kServiceHealth);
FOCUSDEPTH_TOPIC_TRAITS(FocalFrameLocal, local::kFocalFrame);
FOCUSDEPTH_TOPIC_TRAITS(LocalFrameReady, local::kFrameReady);

#undef FOCUSDEPTH_TOPIC_TRAITS

}  // namespace focusdepth
