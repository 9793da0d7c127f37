#include "dds/local_frame_receiver.hpp"

namespace focusdepth {

LocalFrameReceiver::LocalFrameReceiver(DdsParticipant& participant, std::uint32_t worker_id, std::function<void()> wake)
    : worker_id_(worker_id), echo_writer_(participant.make_writer<msg::LocalFrameReady>()) {
  ReaderOptions options;
  options.channel = worker_id;
  options.on_data_available = std::move(wake);
  reader_ = participant.make_reader<msg::FocalFrameLocal>(nullptr, std::move(options));
}

LocalFrameReceiver::~LocalFrameReceiver() { reader_.reset(); }

void LocalFrameReceiver::echo(std::uint64_t probe) {
  {
    std::lock_guard lock(mutex_);
    if (probe != last_probe_) last_serial_ = 0;  // a new probe: the writer counts its frames from 1 again
    last_probe_ = probe;
  }
  announce();
}

void LocalFrameReceiver::announce() {
  msg::LocalFrameReady r;
  r.worker_id(worker_id_);
  {
    std::lock_guard lock(mutex_);
    if (last_probe_ == 0) return;
    r.probe(last_probe_);
  }
  echo_writer_->publish(r);
}

void LocalFrameReceiver::count(bool intact, std::uint64_t serial) {
  std::lock_guard lock(mutex_);
  ++frames_;
  if (!intact) ++torn_;
  if (serial > last_serial_ + 1) lost_ += serial - last_serial_ - 1;
  if (serial > last_serial_) last_serial_ = serial;
}

std::uint64_t LocalFrameReceiver::frames() const {
  std::lock_guard lock(mutex_);
  return frames_;
}

std::uint64_t LocalFrameReceiver::torn() const {
  std::lock_guard lock(mutex_);
  return torn_;
}

std::uint64_t LocalFrameReceiver::lost() const {
  std::lock_guard lock(mutex_);
  return lost_;
}

}  // namespace focusdepth
