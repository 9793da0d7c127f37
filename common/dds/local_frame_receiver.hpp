#pragma once
// A focus worker's half of zero-copy FocalFrame (dds: zero_copy; local_frame_sender.hpp says the protocol): the
// data-sharing reader of focusdepth/local/FocalFrame/<worker id>, taking frames in place in the writer's pool, and
// the echo of each probe on LocalFrameReady, by which a frame source learns that this reader sees its writer.
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>

#include <focusdepth_local.h>

#include "dds/participant.hpp"
#include "dds/unaligned_field.hpp"

namespace focusdepth {

class LocalFrameReceiver {
 public:
  // `wake` runs on a Fast DDS listener thread when a sample arrived: it should only wake the thread that takes.
  LocalFrameReceiver(DdsParticipant& participant, std::uint32_t worker_id, std::function<void()> wake);
  ~LocalFrameReceiver();
  LocalFrameReceiver(const LocalFrameReceiver&) = delete;
  LocalFrameReceiver& operator=(const LocalFrameReceiver&) = delete;

  // The next frame, in place, to `use(const msg::FocalFrameLocal&)`, which must not keep it (the loan is
  // returned after). Probes met on the way are echoed and skipped. nullopt: no frame there; false: the writer
  // reused the sample's slot while `use` ran, so its result must be dropped (counted in torn()). A gap in the
  // frames' serials before this one is counted in lost().
  template <class Use>
  std::optional<bool> take(Use&& use) {
    for (;;) {
      std::uint64_t probe = 0, serial = 0;
      const std::optional<bool> intact = reader_->take_loaned([&](const msg::FocalFrameLocal& s) {
        const auto sample_probe = load_unaligned<std::uint64_t>(s.probe());
        if (sample_probe != 0) {
          probe = sample_probe;
        } else {
          serial = load_unaligned<std::uint64_t>(s.serial());
          use(s);
        }
      });
      if (!intact) return std::nullopt;
      if (probe == 0) {
        count(*intact, serial);
        return intact;
      }
      if (*intact) echo(probe);
    }
  }

  // The last probe echoed again (with every WorkerStatus: the echo topic keeps one sample, and a frame source
  // that started after the probe's echo was sent still learns it).
  void announce();
  std::uint64_t unread() const { return reader_->unread(); }
  std::uint64_t frames() const;  // taken in place
  std::uint64_t torn() const;    // of those, overwritten while in use
  // Frames the writer sent that never came to be taken (its keep-last history reused their slots first), seen
  // from the gaps in their serials: a loss shows once a later frame arrives (keep-last loses the oldest).
  std::uint64_t lost() const;

 private:
  void echo(std::uint64_t probe);
  void count(bool intact, std::uint64_t serial);

  std::uint32_t worker_id_;
  std::unique_ptr<Writer<msg::LocalFrameReady>> echo_writer_;
  mutable std::mutex mutex_;
  std::uint64_t last_probe_ = 0, frames_ = 0, torn_ = 0, lost_ = 0;
  std::uint64_t last_serial_ = 0;                         // of the last frame since last_probe_
  std::unique_ptr<Reader<msg::FocalFrameLocal>> reader_;  // last: no wake before the rest exists
};

}  // namespace focusdepth
