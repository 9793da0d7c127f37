#include "dds/discovery_trace.hpp"

#include <cstdlib>
#include <cstring>
#include <map>
#include <mutex>
#include <sstream>

#include <fastdds/dds/domain/DomainParticipant.hpp>

#include "program/log.hpp"

namespace focusdepth {
namespace {
namespace dds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;

std::string prefix_text(const rtps::GuidPrefix_t& prefix) {
  std::ostringstream s;
  s << prefix;
  return s.str();
}

class DiscoveryTrace final : public dds::DomainParticipantListener {
 public:
  explicit DiscoveryTrace(std::string name) : name_(std::move(name)) {}

  void on_participant_discovery(dds::DomainParticipant*, rtps::ParticipantDiscoveryInfo&& info) override {
    const char* what = "?";
    switch (info.status) {
      case rtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT: what = "discovered"; break;
      case rtps::ParticipantDiscoveryInfo::CHANGED_QOS_PARTICIPANT: what = "changed"; break;
      case rtps::ParticipantDiscoveryInfo::REMOVED_PARTICIPANT: what = "removed"; break;
      case rtps::ParticipantDiscoveryInfo::DROPPED_PARTICIPANT: what = "dropped (lease expired)"; break;
    }
    const std::string prefix = prefix_text(info.info.m_guid.guidPrefix);
    {
      std::lock_guard lock(mutex_);
      names_[prefix] = info.info.m_participantName.to_string();
    }
    if (info.status == rtps::ParticipantDiscoveryInfo::CHANGED_QOS_PARTICIPANT) return;  // every announcement
    log_printf(LogLevel::info, "dds trace %s: participant %s %s (%s)", name_.c_str(),
               info.info.m_participantName.c_str(), what, prefix.c_str());
  }

#if HAVE_SECURITY
  void onParticipantAuthentication(dds::DomainParticipant*, rtps::ParticipantAuthenticationInfo&& info) override {
    const bool ok = info.status == rtps::ParticipantAuthenticationInfo::AUTHORIZED_PARTICIPANT;
    log_printf(LogLevel::info, "dds trace %s: participant %s %s", name_.c_str(), peer(info.guid.guidPrefix).c_str(),
               ok ? "authenticated" : "NOT authenticated");
  }
#endif

  void on_subscriber_discovery(dds::DomainParticipant*, rtps::ReaderDiscoveryInfo&& info) override {
    endpoint("reader", info.info.topicName().c_str(), info.info.guid().guidPrefix,
             info.status == rtps::ReaderDiscoveryInfo::DISCOVERED_READER,
             info.status == rtps::ReaderDiscoveryInfo::REMOVED_READER);
  }

  void on_publisher_discovery(dds::DomainParticipant*, rtps::WriterDiscoveryInfo&& info) override {
    endpoint("writer", info.info.topicName().c_str(), info.info.guid().guidPrefix,
             info.status == rtps::WriterDiscoveryInfo::DISCOVERED_WRITER,
             info.status == rtps::WriterDiscoveryInfo::REMOVED_WRITER);
  }

 private:
  // A remote reader or writer found or gone (QoS changes are not logged: they repeat).
  void endpoint(const char* kind, const char* topic, const rtps::GuidPrefix_t& prefix, bool discovered, bool removed) {
    if (!discovered && !removed) return;
    log_printf(LogLevel::info, "dds trace %s: %s of %s %s at %s", name_.c_str(), kind, topic,
               discovered ? "discovered" : "removed", peer(prefix).c_str());
  }

  // The peer's name once its participant was discovered, else its GUID prefix.
  std::string peer(const rtps::GuidPrefix_t& prefix) {
    const std::string text = prefix_text(prefix);
    std::lock_guard lock(mutex_);
    const auto it = names_.find(text);
    return it == names_.end() ? text : it->second + " (" + text + ")";
  }

  const std::string name_;
  std::mutex mutex_;
  std::map<std::string, std::string> names_;
};

}  // namespace

bool discovery_trace_requested() {
  const char* value = std::getenv("FOCUSDEPTH_DDS_TRACE");
  return value != nullptr && std::strcmp(value, "discovery") == 0;
}

std::unique_ptr<dds::DomainParticipantListener> make_discovery_trace(const std::string& name) {
  return std::make_unique<DiscoveryTrace>(name);
}

}  // namespace focusdepth
