// focusdepth replay --mcap FILE : a `record --mcap` recording's SweepInfos and FocalFrames published again, as the
// bytes recorded, at the pace they were received (their log times), in place of acquisition; the DepthMaps that
// come back are counted. The FocalFrames keep their recorded worker_id: the same workers must be running.
#include "focusdepth/dds_clients/dds_cmd_replay_mcap.hpp"

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <fastdds/dds/core/status/PublicationMatchedStatus.hpp>

#include "program/command_line.hpp"
#include "config/config_error.hpp"
#include "dds/participant.hpp"
#include "dds/topic_names.hpp"
#include "focusdepth/dds_clients/dds_command_settings.hpp"
#include "io/mcap_reader.hpp"
#include "program/log.hpp"
#include "program/stop_signal.hpp"
#include "focusdepth/dds_clients/raw_cdr_type.hpp"

namespace fdds = eprosima::fastdds::dds;  // Topic.hpp declares a global ::dds

namespace focusdepth {
namespace {

// Options (the command's usage, in dds_cmd_replay.cpp, lists them):
//     --config FILE          deployment file whose dds: section to use
//     --readers N            FocalFrame readers (workers, recorders) to wait for before sending (default 1)
//     --sweep-readers N      SweepInfo readers (depth_fit, recorders, brake_monitor) to wait for too (default 1)
//     --discovery-timeout S  wait this long for them (default 10)
//     --wait S               after the last frame, wait this long for DepthMaps (default 3)

// One topic's writer of recorded bytes.
class RawWriter {
 public:
  RawWriter(DdsParticipant& p, const TopicSpec& spec, fdds::TypeSupport type)
      : participant_(p), writer_(p.create_writer(spec, type, nullptr)) {}
  ~RawWriter() { participant_.delete_writer(writer_); }
  RawWriter(const RawWriter&) = delete;
  RawWriter& operator=(const RawWriter&) = delete;
  bool publish(const std::string& bytes) {
    sample_.bytes.assign(bytes.begin(), bytes.end());
    return writer_->write(&sample_);
  }
  int matched() const {
    fdds::PublicationMatchedStatus s;
    writer_->get_publication_matched_status(s);
    return s.current_count;
  }

 private:
  DdsParticipant& participant_;
  fdds::DataWriter* writer_;
  RawSample sample_;
};

// One attempt's DDS side; members in this order so the writers and the reader go before their participant.
struct McapReplayLinks {
  McapReplayLinks(const DdsSettings& settings, std::atomic<int>& maps)
      : participant(settings, "replay"),
        depth(participant.make_reader<msg::DepthMap>([&maps](const msg::DepthMap&) { ++maps; })),
        infos(participant, topic::kSweepInfo, fdds::TypeSupport(new RawCdrType<msg::SweepInfo>())),
        frames(participant, topic::kFocalFrame, fdds::TypeSupport(new RawCdrType<msg::FocalFrame>())) {}
  DdsParticipant participant;
  std::unique_ptr<Reader<msg::DepthMap>> depth;
  RawWriter infos, frames;
};

}  // namespace

int run_replay_mcap(const std::vector<std::string>& args) {
  const CommandLine cl(args, {{"--mcap", true},
                              {"--config", true},
                              {"--discovery-timeout", true},
                              {"--wait", true},
                              {"--readers", true},
                              {"--sweep-readers", true}});
  cl.expect_positional(0, "");
  const std::string file = cl.required("--mcap");
  const double discovery_s = cl.double_value("--discovery-timeout", 10, 0, 600);
  const double wait_s = cl.double_value("--wait", 3, 0, 600);
  const int readers = cl.int_value("--readers", 1, 1, 1000);
  const int sweep_readers = cl.int_value("--sweep-readers", 1, 0, 1000);
  const DdsSettings settings = command_dds_settings(cl.value("--config"));
  const McapReader recording(file);
  // The recording's topic names are the wire names of its naming (ROS 2's without rt/): match either.
  const auto is = [&](const McapChannel& c, const TopicSpec& spec) {
    for (DdsNaming n : {DdsNaming::native, DdsNaming::ros2}) {
      const std::string t = topic_names(spec, n).topic;
      if (c.topic == t || "rt" + c.topic == t) return true;
    }
    return false;
  };
  std::size_t infos = 0, frames = 0;
  recording.for_each_message([&](const McapChannel& c, const McapMessage&) {
    infos += is(c, topic::kSweepInfo);
    frames += is(c, topic::kFocalFrame);
  });
  if (frames == 0) throw InputError(file + ": holds no FocalFrame messages to replay");

  stop_on_signals();
  std::printf("replay: %s: %zu SweepInfo and %zu FocalFrame messages\n", file.c_str(), infos, frames);
  std::fflush(stdout);
  std::atomic<int> maps{0};
  std::unique_ptr<McapReplayLinks> links;
  try {
    links = discover_with_new_participants(
        [&] { return std::make_unique<McapReplayLinks>(settings, maps); },
        [&](McapReplayLinks& l) {
          // SweepInfo is volatile: one sent before depth_fit's reader matched is lost, and its sweep times out
          // (the FocalFrame readers alone say nothing of depth_fit, which reads FocusMeasure).
          const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(discovery_s);
          const auto discovered = [&] { return l.frames.matched() >= readers && l.infos.matched() >= sweep_readers; };
          while (!discovered() && std::chrono::steady_clock::now() < until && !stop_requested()) {
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
          }
          if (discovered()) return;
          char what[160];
          std::snprintf(what, sizeof what, "%d of %d FocalFrame readers, %d of %d SweepInfo readers within %.1f s",
                        l.frames.matched(), readers, l.infos.matched(), sweep_readers, discovery_s);
          throw std::runtime_error(what);
        });
  } catch (const std::runtime_error& e) {
    log_printf(LogLevel::error, "focusdepth replay: %s", e.what());
    return 1;
  }
  RawWriter& info_writer = links->infos;
  RawWriter& frame_writer = links->frames;
  // Matching is seen from our side first: let discovery finish on the far side too (as replay from a folder does).
  std::this_thread::sleep_for(std::chrono::milliseconds(300));

  // Paced by the recorded log times, from now.
  const auto start = std::chrono::steady_clock::now();
  std::uint64_t first_log = 0;
  bool started = false;
  std::size_t sent_infos = 0, sent_frames = 0, failed = 0;
  recording.for_each_message([&](const McapChannel& c, const McapMessage& m) {
    const bool info = is(c, topic::kSweepInfo), frame = is(c, topic::kFocalFrame);
    if ((!info && !frame) || stop_requested()) return;
    if (!started) first_log = m.log_time, started = true;
    std::this_thread::sleep_until(start + std::chrono::nanoseconds(m.log_time - first_log));
    const bool ok = (info ? info_writer : frame_writer).publish(m.data);
    failed += !ok;
    (info ? sent_infos : sent_frames) += ok;
  });
  const auto wait_until = std::chrono::steady_clock::now() + std::chrono::duration<double>(wait_s);
  while (std::chrono::steady_clock::now() < wait_until && !stop_requested()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  links->depth.reset();
  std::printf("replay: published %zu SweepInfo and %zu FocalFrame (%zu refused by DDS); %d DepthMaps received\n",
              sent_infos, sent_frames, failed, maps.load());
  std::fflush(stdout);
  return 0;
}

}  // namespace focusdepth
