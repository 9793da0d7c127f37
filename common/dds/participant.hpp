#pragma once
// One DomainParticipant of a process, made from an XML profile, with one publisher and one subscriber; it makes
// typed writers and readers for the topics of topics.hpp with their QoS. Destroy every Writer and Reader before
// their DdsParticipant (declare the participant first among a node's members).
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "dds/dds_error.hpp"
#include "dds/dds_settings.hpp"
#include "dds/reader.hpp"
#include "dds/topics.hpp"
#include "dds/writer.hpp"

namespace focusdepth {

class DdsParticipant {
 public:
  // Loads settings.profile_file, then creates the participant from settings.participant_profile on
  // settings.domain_id. `name` is the participant's name in discovery (e.g. "lens_control") and, with
  // settings.security on, its identity unless the settings name another. Throws DdsError, or DdsSecurityError
  // (an InputError: exit 2) for a security file that cannot be used or an endpoint its permissions refuse.
  DdsParticipant(const DdsSettings& settings, const std::string& name);
  ~DdsParticipant();
  DdsParticipant(const DdsParticipant&) = delete;
  DdsParticipant& operator=(const DdsParticipant&) = delete;

  // channel: a per-worker topic (topic::local), named spec.name/<channel>.
  template <class Msg>
  std::unique_ptr<Writer<Msg>> make_writer(std::optional<std::uint32_t> channel = std::nullopt) {
    return std::make_unique<Writer<Msg>>(*this, channel);
  }
  // on_sample runs on a Fast DDS listener thread, one call per valid sample, never concurrently for one reader.
  // An empty on_sample makes a polling reader: use Reader::take / wait_for_data.
  template <class Msg, class Callback>
  std::unique_ptr<Reader<Msg>> make_reader(Callback on_sample, ReaderOptions options);
  template <class Msg, class Callback>
  std::unique_ptr<Reader<Msg>> make_reader(Callback on_sample);

  eprosima::fastdds::dds::DomainParticipant& native() { return *participant_; }
  const DdsSettings& settings() const { return settings_; }

  // For Writer and Reader: entities on the topic of `spec` (type registered and topic made on first use).
  // worker_id (FocalFrame only) makes the reader's topic a content-filtered one that passes only that worker;
  // channel names one of a spec's per-worker topics (spec.name/<channel>).
  eprosima::fastdds::dds::DataWriter* create_writer(const TopicSpec& spec, eprosima::fastdds::dds::TypeSupport type,
                                                    eprosima::fastdds::dds::DataWriterListener* listener,
                                                    const std::optional<std::uint32_t>& channel = std::nullopt);
  eprosima::fastdds::dds::DataReader* create_reader(const TopicSpec& spec, eprosima::fastdds::dds::TypeSupport type,
                                                    const std::optional<std::uint32_t>& worker_id,
                                                    eprosima::fastdds::dds::DataReaderListener* listener,
                                                    const eprosima::fastdds::dds::StatusMask& mask,
                                                    const std::optional<std::uint32_t>& channel = std::nullopt);
  void delete_writer(eprosima::fastdds::dds::DataWriter* writer);
  void delete_reader(eprosima::fastdds::dds::DataReader* reader);

 private:
  eprosima::fastdds::dds::Topic* topic(const TopicSpec& spec, eprosima::fastdds::dds::TypeSupport type,
                                       const std::optional<std::uint32_t>& channel);
  eprosima::fastdds::dds::TopicDescription* filtered_topic(const TopicSpec& spec,
                                                           eprosima::fastdds::dds::Topic* topic,
                                                           std::uint32_t worker_id);

  DdsSettings settings_;
  std::string name_;
  std::unique_ptr<eprosima::fastdds::dds::DomainParticipantListener> trace_;  // FOCUSDEPTH_DDS_TRACE=discovery
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::mutex mutex_;  // guards the maps: writers and readers may be made from several threads
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics_;
  std::map<std::string, eprosima::fastdds::dds::TopicDescription*> filtered_topics_;
};

template <class Msg, class Callback>
std::unique_ptr<Reader<Msg>> DdsParticipant::make_reader(Callback on_sample, ReaderOptions options) {
  return std::make_unique<Reader<Msg>>(*this, typename Reader<Msg>::Callback(std::move(on_sample)),
                                       std::move(options));
}

template <class Msg, class Callback>
std::unique_ptr<Reader<Msg>> DdsParticipant::make_reader(Callback on_sample) {
  return make_reader<Msg>(std::move(on_sample), ReaderOptions{});
}

}  // namespace focusdepth
