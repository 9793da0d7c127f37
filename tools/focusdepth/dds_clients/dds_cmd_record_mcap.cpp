// focusdepth record --mcap FILE : every focusdepth topic, as the CDR bytes received, into one MCAP file that
// Foxglove and the MCAP tools open without ROS: one channel per topic, each with the IDL (idl/focusdepth.idl, the
// `omgidl` schema encoding) as its schema, message encoding `cdr`. The samples are kept as serialized (a
// TopicDataType that copies the payload instead of decoding it), so what is recorded is what was on the wire.
// The file is written under a hidden temporary name beside FILE and renamed to FILE at the end: a run that is
// killed or fails leaves no half file under FILE.
#include "focusdepth/dds_clients/dds_cmd_record_mcap.hpp"

#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "program/command_line.hpp"
#include "config/config_error.hpp"
#include "dds/participant.hpp"
#include "dds/topic_names.hpp"
#include "dds/topic_traits.hpp"
#include "focusdepth/dds_clients/dds_command_settings.hpp"
#include "focusdepth_idl_text.hpp"
#include "io/mcap_writer.hpp"
#include "program/log.hpp"
#include "program/stop_signal.hpp"
#include "focusdepth/dds_clients/raw_cdr_type.hpp"

namespace fs = std::filesystem;
namespace fdds = eprosima::fastdds::dds;  // Topic.hpp declares a global ::dds

namespace focusdepth {
namespace {

// Options (the command's usage, in dds_cmd_record.cpp, lists them):
//     --mcap FILE     the recording (must not exist; its folder must)
//     --config FILE   deployment file: its dds: section (default: local.xml, or env)
//     --seconds S     stop after S seconds (default 0: none)
//     --sweeps N      stop once N sweeps were recorded whole (SweepInfo and every plane's FocalFrame); with
//                     --seconds, fewer than N by then is an error

// Counts sweeps recorded whole, for --sweeps: a SweepInfo and a FocalFrame for each of its planes.
class SweepCounter {
 public:
  void on_info(const msg::SweepInfo& i) { plan_[i.sweep_id()] = i.plane_count(); }
  void on_frame(const msg::FocalFrame& f) { planes_[f.sweep_id()].insert(f.plane_index()); }
  int whole() const {
    int n = 0;
    for (const auto& [id, count] : plan_) {
      const auto it = planes_.find(id);
      if (count > 0 && it != planes_.end() && it->second.size() >= count) ++n;
    }
    return n;
  }

 private:
  std::map<std::uint32_t, std::uint32_t> plan_;
  std::map<std::uint32_t, std::set<std::uint32_t>> planes_;
};

using SampleCounter = std::function<void(const RawSample&, SweepCounter&)>;

std::uint64_t now_ns() {
  return static_cast<std::uint64_t>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
          .count());
}

// The recording in progress: the writer, shared by every topic's listener thread.
class Recording {
 public:
  Recording(std::ostream& out, DdsNaming naming) : writer_(out, McapWriterOptions{}), naming_(naming) {}

  std::uint16_t channel(const TopicSpec& spec) {
    std::lock_guard lock(mutex_);
    // Each topic's schema is the whole IDL under the type's scoped name: the omgidl encoding names the root type.
    const std::uint16_t schema = writer_.add_schema(spec.type, "omgidl", kFocusdepthIdlText);
    const TopicNames names = topic_names(spec, naming_);
    // ROS 2 tools show topics without the rt/ prefix of the wire.
    const std::string topic = names.topic.rfind("rt/", 0) == 0 ? names.topic.substr(2) : names.topic;
    const std::uint16_t id = writer_.add_channel(schema, topic, "cdr", {{"dds_type", names.type}});
    topics_[id] = topic;
    return id;
  }

  // `count` (SweepInfo, FocalFrame) feeds the sweep counter under the same lock.
  void write(std::uint16_t channel, const RawSample& s, const fdds::SampleInfo& info, const SampleCounter& count) {
    std::lock_guard lock(mutex_);
    const std::int64_t source = info.source_timestamp.to_ns();
    writer_.write_message(channel, ++sequence_[channel], now_ns(), source > 0 ? static_cast<std::uint64_t>(source) : 0,
                          s.bytes.data(), s.bytes.size());
    if (count) count(s, sweeps_);
  }

  int whole_sweeps() {
    std::lock_guard lock(mutex_);
    return sweeps_.whole();
  }

  // Closes the file's structure; then the per-topic counts.
  std::map<std::string, std::uint64_t> finish() {
    std::lock_guard lock(mutex_);
    writer_.finish();
    std::map<std::string, std::uint64_t> counts;
    for (const auto& [id, topic] : topics_) counts[topic] = writer_.message_count(id);
    return counts;
  }
  std::uint64_t messages() {
    std::lock_guard lock(mutex_);
    return writer_.message_count();
  }

 private:
  std::mutex mutex_;
  McapWriter writer_;
  DdsNaming naming_;
  std::map<std::uint16_t, std::string> topics_;
  std::map<std::uint16_t, std::uint32_t> sequence_;
  SweepCounter sweeps_;  // guarded by mutex_
};

// One topic's reader, handing each sample's bytes to the recording.
class RawReader : public fdds::DataReaderListener {
 public:
  RawReader(DdsParticipant& participant, const TopicSpec& spec, fdds::TypeSupport type, Recording& recording,
            SampleCounter count)
      : participant_(participant), recording_(recording), count_(std::move(count)) {
    channel_ = recording_.channel(spec);
    reader_ = participant_.create_reader(spec, type, std::nullopt, this, fdds::StatusMask::data_available());
  }
  ~RawReader() override { participant_.delete_reader(reader_); }
  RawReader(const RawReader&) = delete;
  RawReader& operator=(const RawReader&) = delete;

  void on_data_available(fdds::DataReader* reader) override {
    fdds::SampleInfo info;
    while (reader->take_next_sample(&sample_, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      recording_.write(channel_, sample_, info, count_);
    }
  }

 private:
  DdsParticipant& participant_;
  Recording& recording_;
  SampleCounter count_;
  std::uint16_t channel_ = 0;
  RawSample sample_;  // reused: frames are large
  fdds::DataReader* reader_ = nullptr;
};

template <class Msg>
std::unique_ptr<RawReader> make_reader(DdsParticipant& p, Recording& r,
                                      SampleCounter count = {}) {
  return std::make_unique<RawReader>(p, TopicTraits<Msg>::spec, fdds::TypeSupport(new RawCdrType<Msg>()), r,
                                     std::move(count));
}

// The hidden temporary name beside `file`, and its removal unless committed.
class StagedFile {
 public:
  explicit StagedFile(const std::string& file) : file_(file) {
    const fs::path p(file);
    std::string name = ".";  // appended piecewise: GCC 12's -Wrestrict misfires on "." + string
    name += p.filename().string();
    name += ".partial-" + std::to_string(::getpid());
    staged_ = (p.parent_path() / name).string();
  }
  ~StagedFile() {
    if (!committed_) {
      std::error_code ec;
      fs::remove(staged_, ec);
    }
  }
  StagedFile(const StagedFile&) = delete;
  StagedFile& operator=(const StagedFile&) = delete;
  const std::string& path() const { return staged_; }
  void commit() {
    std::error_code ec;
    fs::rename(staged_, file_, ec);
    if (ec) throw InputError(file_ + ": cannot move the recording into place: " + ec.message());
    committed_ = true;
  }

 private:
  std::string file_, staged_;
  bool committed_ = false;
};

}  // namespace

int run_record_mcap(const std::vector<std::string>& args) {
  const CommandLine cl(args, {{"--mcap", true}, {"--config", true}, {"--seconds", true}, {"--sweeps", true}});
  cl.expect_positional(0, "");
  const std::string file = cl.required("--mcap");
  const double seconds = cl.double_value("--seconds", 0, 0, 1e6);
  const int target = cl.int_value("--sweeps", 0, 1, 1'000'000);
  const DdsSettings settings = command_dds_settings(cl.value("--config"));
  if (fs::exists(file)) throw InputError(file + ": already exists; record into a new file");
  const fs::path folder = fs::path(file).parent_path().empty() ? fs::path(".") : fs::path(file).parent_path();
  if (!fs::is_directory(folder)) throw InputError(file + ": its folder " + folder.string() + " does not exist");
  StagedFile staged(file);
  std::ofstream out(staged.path(), std::ios::binary | std::ios::trunc);
  if (!out) throw InputError(file + ": cannot write " + staged.path());

  stop_on_signals();
  std::map<std::string, std::uint64_t> counts;
  int sweeps = 0;
  const char* ended = "stopped (signal)";
  double elapsed = 0;
  {
    DdsParticipant participant(settings, "record");
    Recording recording(out, settings.naming);
    std::vector<std::unique_ptr<RawReader>> readers;
    readers.push_back(make_reader<msg::LensCommand>(participant, recording));
    readers.push_back(make_reader<msg::LensState>(participant, recording));
    readers.push_back(make_reader<msg::SweepInfo>(participant, recording, [](const RawSample& s, SweepCounter& c) {
      msg::SweepInfo i;
      if (RawCdrType<msg::SweepInfo>::decode(s.bytes, i)) c.on_info(i);
    }));
    readers.push_back(make_reader<msg::FocalFrame>(participant, recording, [](const RawSample& s, SweepCounter& c) {
      msg::FocalFrame f;
      if (RawCdrType<msg::FocalFrame>::decode(s.bytes, f)) c.on_frame(f);
    }));
    readers.push_back(make_reader<msg::FocusMeasure>(participant, recording));
    readers.push_back(make_reader<msg::WorkerStatus>(participant, recording));
    readers.push_back(make_reader<msg::DepthMap>(participant, recording));
    readers.push_back(make_reader<msg::VehicleState>(participant, recording));
    readers.push_back(make_reader<msg::BrakeDecision>(participant, recording));
    readers.push_back(make_reader<msg::ServiceHealth>(participant, recording));
    std::printf("record: listening on %zu topics (domain %d, %s naming), writing %s\n", readers.size(),
                settings.domain_id, to_string(settings.naming), file.c_str());
    std::fflush(stdout);

    const auto start = std::chrono::steady_clock::now();
    while (!stop_requested()) {
      elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (target > 0 && (sweeps = recording.whole_sweeps()) >= target) {
        ended = "sweeps recorded";
        break;
      }
      if (seconds > 0 && elapsed >= seconds) {
        ended = "time is up";
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    readers.clear();  // no sample arrives while the file is closed
    sweeps = recording.whole_sweeps();
    counts = recording.finish();
  }
  out.close();
  if (!out) throw InputError(file + ": writing " + staged.path() + " failed (disk full?)");
  staged.commit();
  std::uint64_t total = 0;
  for (const auto& [topic, n] : counts) total += n;
  std::printf("record: %llu messages, %d whole sweeps, in %.1f s (%s) -> %s\n", static_cast<unsigned long long>(total),
              sweeps, elapsed, ended, file.c_str());
  for (const auto& [topic, n] : counts) std::printf("  %s %llu\n", topic.c_str(), static_cast<unsigned long long>(n));
  std::fflush(stdout);
  if (target > 0 && sweeps < target && !stop_requested()) {
    log_printf(LogLevel::error, "focusdepth record: only %d of %d sweeps recorded within %.1f s", sweeps, target,
               seconds);
    return 1;
  }
  return 0;
}

}  // namespace focusdepth
