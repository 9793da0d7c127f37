// dds_probe --config FILE --name NAME [--listen T,...] [--forge T,...] [--seconds S]: joins the deployment's DDS
// domain as participant NAME (with DDS Security: identity NAME), counts the samples of each --listen topic it
// receives, and publishes made-up samples on each --forge topic (DepthMap: an obstacle 0.6 m ahead filling the
// map, sweep id 777; VehicleState: 5 m/s) ten times a second, for S seconds (default 5). Prints
// "received TOPIC N" per listened topic (forged samples, its own or another probe's, not counted), "forged
// TOPIC N" per forged one. What an intruder or another team's
// consumer would do: the DDS Security tests (tests/integration/test_security_*.sh) show what it achieves.
// Exit 2 for bad arguments or a refused identity/endpoint, 1 for other DDS failures.
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "config/deployment_file.hpp"
#include "dds/participant.hpp"
#include "dds/stamp.hpp"
#include "program/program_main.hpp"

namespace focusdepth {
namespace {

struct Args {
  std::string config, name;
  std::vector<std::string> listen, forge;
  double seconds = 5.0;
};

std::vector<std::string> split(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

const std::vector<OptionSpec> kOptions = {
    {"--config", true}, {"--name", true}, {"--listen", true}, {"--forge", true}, {"--seconds", true}};

Args parse(const CommandLine& cl) {
  cl.expect_positional(0, "");
  Args a;
  a.config = cl.required("--config");
  a.name = cl.required("--name");
  a.listen = split(cl.value_or("--listen", ""));
  a.forge = split(cl.value_or("--forge", ""));
  a.seconds = cl.double_value("--seconds", a.seconds, 0.001, 600);
  return a;
}

// One counting reader per listened topic, kept alive by type erasure.
struct Listening {
  std::atomic<long> count{0};
  std::shared_ptr<void> reader;
};

constexpr std::uint32_t kForgedSweep = 777;

// Forged samples are not counted: a probe that forges and listens on one topic hears itself.
bool is_forged(const msg::DepthMap& m) { return m.sweep_id() == kForgedSweep; }
bool is_forged(const msg::VehicleState& v) { return v.speed_mps() == 5.0 && v.accel_mps2() == -1.0; }
template <class Msg>
bool is_forged(const Msg&) { return false; }

template <class Msg>
std::shared_ptr<void> counting_reader(DdsParticipant& p, std::atomic<long>& count) {
  return std::shared_ptr<void>(p.make_reader<Msg>([&count](const Msg& m) {
    if (!is_forged(m)) ++count;
  }));
}

std::shared_ptr<void> reader_for(DdsParticipant& p, const std::string& topic, std::atomic<long>& count) {
  if (topic == "DepthMap") return counting_reader<msg::DepthMap>(p, count);
  if (topic == "BrakeDecision") return counting_reader<msg::BrakeDecision>(p, count);
  if (topic == "VehicleState") return counting_reader<msg::VehicleState>(p, count);
  if (topic == "ServiceHealth") return counting_reader<msg::ServiceHealth>(p, count);
  if (topic == "LensState") return counting_reader<msg::LensState>(p, count);
  if (topic == "SweepInfo") return counting_reader<msg::SweepInfo>(p, count);
  if (topic == "FocalFrame") return counting_reader<msg::FocalFrame>(p, count);
  throw InputError("--listen " + topic + ": not one of DepthMap, BrakeDecision, VehicleState, ServiceHealth, "
                   "LensState, SweepInfo, FocalFrame");
}

msg::DepthMap forged_map() {
  msg::DepthMap m;
  m.sweep_id(kForgedSweep);
  m.width(64);
  m.height(48);
  m.metric(true);
  m.depth(std::vector<float>(64 * 48, 0.6f));
  m.confidence(std::vector<float>(64 * 48, 1.0f));
  m.coverage(1.0);
  m.frames_used(30);
  m.frames_expected(30);
  m.complete(true);
  m.method("heisenberg");
  return m;
}

// A publisher of forged samples on `topic`, as a callable run every tick.
std::function<bool()> forger_for(DdsParticipant& p, const std::string& topic) {
  if (topic == "DepthMap") {
    std::shared_ptr<Writer<msg::DepthMap>> w = p.make_writer<msg::DepthMap>();
    return [w, m = forged_map()]() mutable {
      m.stamp_ns(stamp_now_ns());
      return w->publish(m);
    };
  }
  if (topic == "VehicleState") {
    std::shared_ptr<Writer<msg::VehicleState>> w = p.make_writer<msg::VehicleState>();
    return [w]() {
      msg::VehicleState v;
      v.stamp_ns(stamp_now_ns());
      v.speed_mps(5.0);
      v.accel_mps2(-1.0);  // with 5.0: the mark of a forged state
      return w->publish(v);
    };
  }
  throw InputError("--forge " + topic + ": not one of DepthMap, VehicleState");
}

int run(const Args& args) {
  YamlSection root = load_deployment(args.config);
  YamlSection section = root.section("dds", true);
  DdsParticipant participant(DdsSettings::from_yaml(section), args.name);
  std::map<std::string, Listening> listening;
  for (const auto& t : args.listen) listening[t].reader = reader_for(participant, t, listening[t].count);
  std::vector<std::pair<std::string, std::function<bool()>>> forgers;
  for (const auto& t : args.forge) forgers.emplace_back(t, forger_for(participant, t));
  std::map<std::string, long> forged;
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(args.seconds);
  while (std::chrono::steady_clock::now() < end) {
    for (auto& [topic, forge] : forgers) forged[topic] += forge() ? 1 : 0;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  for (auto& [topic, l] : listening) std::printf("received %s %ld\n", topic.c_str(), l.count.load());
  for (auto& [topic, n] : forged) std::printf("forged %s %ld\n", topic.c_str(), n);
  for (auto& [topic, l] : listening) l.reader.reset();  // before the participant
  forgers.clear();
  return 0;
}

}  // namespace
}  // namespace focusdepth

int main(int argc, char** argv) {
  static const char* const kUsage =
      "usage: dds_probe --config FILE --name NAME [--listen T,...] [--forge T,...] [--seconds S]\n"
      "  joins the deployment's DDS domain as NAME (its DDS Security identity), counts the samples of each --listen\n"
      "  topic and forges samples on each --forge topic (DepthMap, VehicleState) ten times a second; a test tool.\n"
      "  exit 2: bad arguments or a refused identity/endpoint; 1: other DDS failures\n";
  using namespace focusdepth;
  return run_program("dds_probe", argc, argv, kUsage, kOptions, [](const CommandLine& cl) { return run(parse(cl)); });
}
