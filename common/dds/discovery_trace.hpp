// FOCUSDEPTH_DDS_TRACE=discovery: every participant logs what discovery and DDS Security tell it about its peers
// (a participant found, authenticated, lost; a remote reader or writer found), with the peer's name. It answers "why
// does this process not hear that one" on a deployment without packet captures: which step never happened.
#pragma once

#include <memory>
#include <string>

#include <fastdds/dds/domain/DomainParticipantListener.hpp>

namespace focusdepth {

// True when the environment asks for the trace.
bool discovery_trace_requested();

// A participant listener that logs discovery events at info level, prefixed with the local participant's name.
std::unique_ptr<eprosima::fastdds::dds::DomainParticipantListener> make_discovery_trace(const std::string& name);

}  // namespace focusdepth
