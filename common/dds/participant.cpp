#include "dds/participant.hpp"

#include <charconv>
#include <cstdlib>
#include <filesystem>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/topic/ContentFilteredTopic.hpp>
#include <fastrtps/utils/IPLocator.h>

#include "dds/dds_security.hpp"
#include "dds/discovery_trace.hpp"
#include "dds/qos.hpp"
#include "dds/topic_names.hpp"
#include "dds/worker_filter.hpp"

namespace focusdepth {
namespace {
namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

// FOCUSDEPTH_DISCOVERY_SERVER=<ipv4>:<port> points a CLIENT profile at another discovery server, so one
// cross_host.xml serves every ECU. Ignored for profiles that use no discovery server.
void apply_discovery_server_override(dds::DomainParticipantQos& qos) {
  const char* value = std::getenv("FOCUSDEPTH_DISCOVERY_SERVER");
  if (value == nullptr || *value == '\0') return;
  auto& servers = qos.wire_protocol().builtin.discovery_config.m_DiscoveryServers;
  if (servers.empty()) return;
  const std::string text(value);
  const auto colon = text.rfind(':');
  unsigned port = 0;
  const char* port_end = text.data() + text.size();
  eprosima::fastrtps::rtps::Locator_t locator;
  if (colon == std::string::npos ||
      std::from_chars(text.data() + colon + 1, port_end, port).ptr != port_end || port == 0 || port > 65535 ||
      !eprosima::fastrtps::rtps::IPLocator::setIPv4(locator, text.substr(0, colon))) {
    throw DdsError("environment FOCUSDEPTH_DISCOVERY_SERVER: '" + text + "' is not <ipv4>:<port>");
  }
  locator.kind = LOCATOR_KIND_UDPv4;
  eprosima::fastrtps::rtps::IPLocator::setPhysicalPort(locator, static_cast<std::uint16_t>(port));
  for (auto& server : servers) {
    server.metatrafficUnicastLocatorList.clear();
    server.metatrafficUnicastLocatorList.push_back(locator);
  }
}
// DDS Security 1.1 through Fast DDS's builtin plugins, on whatever transport the profile chose: the files are
// checked first (Fast DDS would only log a line and return no participant).
void apply_security(dds::DomainParticipantQos& qos, const SecurityFiles& files) {
  check_security_files(files);
  auto uri = [](const std::string& file) { return "file://" + std::filesystem::absolute(file).string(); };
  auto& p = qos.properties().properties();
  p.emplace_back("dds.sec.auth.plugin", "builtin.PKI-DH");
  p.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_ca", uri(files.identity_ca));
  p.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_certificate", uri(files.certificate));
  p.emplace_back("dds.sec.auth.builtin.PKI-DH.private_key", uri(files.private_key));
  p.emplace_back("dds.sec.access.plugin", "builtin.Access-Permissions");
  p.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions_ca", uri(files.permissions_ca));
  p.emplace_back("dds.sec.access.builtin.Access-Permissions.governance", uri(files.governance));
  p.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions", uri(files.permissions));
  p.emplace_back("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

// With security on, a refused endpoint is the permissions' doing (Access-Permissions denies it): say which file.
std::string refusal(const DdsSettings& settings, const std::string& participant_name, const char* what,
                    const char* topic) {
  if (!settings.security.enabled) return std::string("DDS ") + what + " on " + topic + ": creation failed";
  const SecurityFiles files = SecurityFiles::of(settings.security, participant_name);
  return std::string("DDS ") + what + " on " + topic + ": refused by DDS Security: permissions " +
         files.permissions + " of identity '" + files.identity + "' do not grant " +
         (std::string(what) == "writer" ? "publish" : "subscribe") + " on " + topic;
}
}  // namespace

DdsParticipant::DdsParticipant(const DdsSettings& settings, const std::string& name)
    : settings_(settings), name_(name) {
  auto* factory = dds::DomainParticipantFactory::get_instance();
  if (factory->load_XML_profiles_file(settings_.profile_file) != ReturnCode_t::RETCODE_OK) {
    throw DdsError("DDS profile file " + settings_.profile_file + ": cannot be loaded (missing or invalid XML)");
  }
  // The profile gives transports and discovery; the name is ours so that discovery tools show the process.
  dds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(settings_.profile_name(), qos) != ReturnCode_t::RETCODE_OK) {
    throw DdsError("DDS profile file " + settings_.profile_file + ": no participant profile '" +
                   settings_.profile_name() + "'");
  }
  qos.name(name);
  apply_discovery_server_override(qos);
  if (settings_.security.enabled) apply_security(qos, SecurityFiles::of(settings_.security, name));
  if (discovery_trace_requested()) trace_ = make_discovery_trace(name);
  participant_ = factory->create_participant(static_cast<dds::DomainId_t>(settings_.domain_id), qos, trace_.get(),
                                             dds::StatusMask::none());  // discovery callbacks are not masked
  if (participant_ == nullptr && settings_.security.enabled) {
    const SecurityFiles files = SecurityFiles::of(settings_.security, name);
    throw DdsSecurityError("DDS participant '" + name + "': DDS Security refused identity '" + files.identity +
                           "' (" + files.certificate + ", permissions " + files.permissions + ", governance " +
                           files.governance + ": see Fast DDS's log line)");
  }
  if (participant_ == nullptr) {
    throw DdsError("DDS participant '" + name + "' from profile '" + settings_.profile_name() + "' in " +
                   settings_.profile_file + " on domain " + std::to_string(settings_.domain_id) +
                   ": creation failed");
  }
  // Both sides of FocalFrame must know the filter class (writer-side filtering needs it on the writer).
  participant_->register_content_filter_factory(WorkerIdFilterFactory::kWorkerFilterClass,
                                                &WorkerIdFilterFactory::instance());
  publisher_ = participant_->create_publisher(participant_->get_default_publisher_qos());
  subscriber_ = participant_->create_subscriber(participant_->get_default_subscriber_qos());
  if (publisher_ == nullptr || subscriber_ == nullptr) {
    factory->delete_participant(participant_);
    throw DdsError("DDS participant '" + name + "': cannot create publisher/subscriber");
  }
}

DdsParticipant::~DdsParticipant() {
  participant_->delete_contained_entities();
  participant_->unregister_content_filter_factory(WorkerIdFilterFactory::kWorkerFilterClass);
  dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

dds::Topic* DdsParticipant::topic(const TopicSpec& spec, dds::TypeSupport type,
                                  const std::optional<std::uint32_t>& channel) {
  std::string suffix;  // built in two steps: GCC 12 warns falsely (-Wrestrict) on "/" + std::to_string()
  if (channel) suffix.append("/").append(std::to_string(*channel));
  auto it = topics_.find(spec.name + suffix);
  if (it != topics_.end()) return it->second;
  if (type.get_type_name() != spec.type) {
    throw DdsError(std::string("DDS topic ") + spec.name + ": spec names type " + spec.type +
                   " but the generated type is " + type.get_type_name());
  }
  // The deployment's naming (native or ROS 2's) gives the wire names; the type is registered under that name.
  const TopicNames names = topic_names(spec, settings_.naming);
  type->setName(names.type.c_str());
  if (type.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
    throw DdsError("DDS type " + names.type + ": cannot be registered");
  }
  dds::Topic* t = participant_->create_topic(names.topic + suffix, names.type, participant_->get_default_topic_qos());
  if (t == nullptr) throw DdsError(std::string("DDS topic ") + spec.name + suffix + ": creation failed");
  topics_.emplace(spec.name + suffix, t);
  return t;
}

dds::TopicDescription* DdsParticipant::filtered_topic(const TopicSpec& spec, dds::Topic* related,
                                                      std::uint32_t worker_id) {
  if (&spec != &topic::kFocalFrame) {
    throw DdsError(std::string("DDS topic ") + spec.name + ": a worker filter applies to FocalFrame only");
  }
  const std::string name = std::string(spec.name) + "/worker_" + std::to_string(worker_id);
  auto it = filtered_topics_.find(name);
  if (it != filtered_topics_.end()) return it->second;
  dds::ContentFilteredTopic* t = participant_->create_contentfilteredtopic(
      name, related, WorkerIdFilterFactory::kWorkerFilterExpression, {std::to_string(worker_id)},
      WorkerIdFilterFactory::kWorkerFilterClass);
  if (t == nullptr) throw DdsError("DDS content-filtered topic " + name + ": creation failed");
  filtered_topics_.emplace(name, t);
  return t;
}

dds::DataWriter* DdsParticipant::create_writer(const TopicSpec& spec, dds::TypeSupport type,
                                               dds::DataWriterListener* listener,
                                               const std::optional<std::uint32_t>& channel) {
  std::lock_guard lock(mutex_);
  dds::Topic* t = topic(spec, type, channel);
  dds::DataWriter* w = publisher_->create_datawriter(t, writer_qos(spec, publisher_->get_default_datawriter_qos()),
                                                     listener, dds::StatusMask::publication_matched());
  if (w == nullptr && settings_.security.enabled) {
    throw DdsSecurityError(refusal(settings_, name_, "writer", spec.name));
  }
  if (w == nullptr) throw DdsError(refusal(settings_, name_, "writer", spec.name));
  return w;
}

dds::DataReader* DdsParticipant::create_reader(const TopicSpec& spec, dds::TypeSupport type,
                                               const std::optional<std::uint32_t>& worker_id,
                                               dds::DataReaderListener* listener, const dds::StatusMask& mask,
                                               const std::optional<std::uint32_t>& channel) {
  std::lock_guard lock(mutex_);
  dds::Topic* t = topic(spec, type, channel);
  dds::TopicDescription* d = worker_id ? filtered_topic(spec, t, *worker_id) : t;
  dds::DataReader* r =
      subscriber_->create_datareader(d, reader_qos(spec, subscriber_->get_default_datareader_qos()), listener, mask);
  if (r == nullptr && settings_.security.enabled) {
    throw DdsSecurityError(refusal(settings_, name_, "reader", spec.name));
  }
  if (r == nullptr) throw DdsError(refusal(settings_, name_, "reader", spec.name));
  return r;
}

void DdsParticipant::delete_writer(dds::DataWriter* writer) {
  if (writer != nullptr) publisher_->delete_datawriter(writer);
}

void DdsParticipant::delete_reader(dds::DataReader* reader) {
  if (reader != nullptr) subscriber_->delete_datareader(reader);
}

}  // namespace focusdepth
