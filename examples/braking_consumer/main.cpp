// braking_consumer: what a braking team's own process needs from focusdepth — subscribe to DepthMap and
// BrakeDecision with plain Fast DDS (topic names, types and QoS from the installed topic table), print one line
// per sample, and cross-check each map with the installed brake rule (focusdepth::brake's obstacle finder).
//   braking_consumer --profile FILE [--participant-profile NAME] [--domain N] [--maps N]
// FILE is the deployment's Fast DDS profile (share/focusdepth/dds/local.xml on one host); the participant profile
// defaults to "focusdepth_" + its stem, the domain to FOCUSDEPTH_DDS_DOMAIN or 0, as the services choose them.
// Exits 0 after N maps (default: run until SIGINT/SIGTERM), 2 on bad arguments, 1 when DDS cannot start.
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <string>
#include <thread>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <focusdepthPubSubTypes.h>
#include <opencv2/core.hpp>

#include "brake/obstacle_finder.hpp"
#include "dds/topics.hpp"
#include "program/version.hpp"
#include "topic_qos.hpp"

namespace fdds = eprosima::fastdds::dds;
namespace msg = focusdepth::msg;

namespace {

std::atomic<bool> g_stop{false};
std::mutex g_out;  // both listeners print

const char* state_name(msg::BrakeState s) {
  switch (s) {
    case msg::CLEAR: return "CLEAR";
    case msg::WARN: return "WARN";
    case msg::BRAKE: return "BRAKE";
    case msg::FAULT: return "FAULT";
  }
  return "?";
}

// Takes every sample of type T as it arrives and hands the valid ones to `print`.
template <class T, class Print>
class PrintingListener : public fdds::DataReaderListener {
 public:
  explicit PrintingListener(Print print) : print_(print) {}
  void on_data_available(fdds::DataReader* reader) override {
    T sample;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      std::lock_guard lock(g_out);
      print_(sample);
    }
  }

 private:
  Print print_;
};

void print_map(const msg::DepthMap& m, std::atomic<int>& maps) {
  std::cout << "map sweep " << m.sweep_id() << " " << m.width() << "x" << m.height() << " coverage "
            << m.coverage() << " method " << m.method();
  const std::size_t cells = static_cast<std::size_t>(m.width()) * m.height();
  if (m.metric() && cells > 0 && m.depth().size() == cells && m.confidence().size() == cells) {
    const int h = static_cast<int>(m.height()), w = static_cast<int>(m.width());
    const cv::Mat depth(h, w, CV_32F, const_cast<float*>(m.depth().data()));
    const cv::Mat confidence(h, w, CV_32F, const_cast<float*>(m.confidence().data()));
    const focusdepth::Obstacle o = focusdepth::find_nearest_obstacle(depth, confidence, focusdepth::ObstacleParams{});
    if (o.found) std::cout << " nearest " << o.distance_m << " m";
  }
  std::cout << std::endl;
  ++maps;
}

void print_decision(const msg::BrakeDecision& d) {
  std::cout << "decision sweep " << d.sweep_id() << " " << state_name(d.state()) << " distance " << d.distance_m()
            << " m ttc " << d.ttc_s() << " s: " << d.reason() << std::endl;
}

struct Args {
  std::string profile, participant_profile;
  int domain = 0;
  int maps = 0;  // 0: until stopped
};

Args parse(int argc, char** argv) {
  Args a;
  if (const char* d = std::getenv("FOCUSDEPTH_DDS_DOMAIN")) a.domain = std::atoi(d);
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string key = argv[i], value = argv[i + 1];
    if (key == "--profile") a.profile = value;
    else if (key == "--participant-profile") a.participant_profile = value;
    else if (key == "--domain") a.domain = std::stoi(value);
    else if (key == "--maps") a.maps = std::stoi(value);
    else throw std::invalid_argument("unknown option " + key);
  }
  if (argc % 2 == 0 || a.profile.empty()) throw std::invalid_argument("--profile FILE is required");
  if (a.participant_profile.empty()) a.participant_profile = "focusdepth_" + std::filesystem::path(a.profile).stem().string();
  return a;
}

}  // namespace

int main(int argc, char** argv) {
  Args args;
  try {
    args = parse(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "braking_consumer: " << e.what() << "\nusage: braking_consumer --profile FILE "
              << "[--participant-profile NAME] [--domain N] [--maps N]\n";
    return 2;
  }
  std::signal(SIGINT, [](int) { g_stop = true; });
  std::signal(SIGTERM, [](int) { g_stop = true; });

  auto* factory = fdds::DomainParticipantFactory::get_instance();
  if (factory->load_XML_profiles_file(args.profile) != ReturnCode_t::RETCODE_OK) {
    std::cerr << "braking_consumer: cannot load the DDS profile file " << args.profile << "\n";
    return 1;
  }
  fdds::DomainParticipant* participant =
      factory->create_participant_with_profile(static_cast<fdds::DomainId_t>(args.domain), args.participant_profile);
  if (!participant) {
    std::cerr << "braking_consumer: no participant from profile " << args.participant_profile << "\n";
    return 1;
  }
  fdds::Subscriber* subscriber = participant->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  fdds::TypeSupport map_type(new msg::DepthMapPubSubType());
  fdds::TypeSupport decision_type(new msg::BrakeDecisionPubSubType());
  map_type.register_type(participant, focusdepth::topic::kDepthMap.type);
  decision_type.register_type(participant, focusdepth::topic::kBrakeDecision.type);
  fdds::Topic* map_topic = participant->create_topic(focusdepth::topic::kDepthMap.name, focusdepth::topic::kDepthMap.type,
                                                    fdds::TOPIC_QOS_DEFAULT);
  fdds::Topic* decision_topic = participant->create_topic(focusdepth::topic::kBrakeDecision.name,
                                                         focusdepth::topic::kBrakeDecision.type, fdds::TOPIC_QOS_DEFAULT);

  std::atomic<int> maps{0};
  auto on_map = [&maps](const msg::DepthMap& m) { print_map(m, maps); };
  PrintingListener<msg::DepthMap, decltype(on_map)> map_listener(on_map);
  PrintingListener<msg::BrakeDecision, decltype(&print_decision)> decision_listener(&print_decision);
  fdds::DataReader* map_reader =
      subscriber->create_datareader(map_topic, reader_qos(focusdepth::topic::kDepthMap), &map_listener);
  fdds::DataReader* decision_reader =
      subscriber->create_datareader(decision_topic, reader_qos(focusdepth::topic::kBrakeDecision), &decision_listener);
  if (!map_reader || !decision_reader) {
    std::cerr << "braking_consumer: cannot create the readers\n";
    return 1;
  }
  std::cerr << "braking_consumer: ready (focusdepth " << focusdepth::kVersion << ", domain " << args.domain << ")"
            << std::endl;
  while (!g_stop && (args.maps == 0 || maps < args.maps)) std::this_thread::sleep_for(std::chrono::milliseconds(20));

  // Listeners first: no callback may run into a reader being deleted.
  map_reader->set_listener(nullptr);
  decision_reader->set_listener(nullptr);
  participant->delete_contained_entities();
  factory->delete_participant(participant);
  std::cerr << "braking_consumer: " << maps << " maps" << std::endl;
  return 0;
}
