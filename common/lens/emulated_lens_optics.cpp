#include "lens/emulated_lens_optics.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>

#include "program/error.hpp"

namespace focusdepth {
namespace {

// The shared layout. An odd sequence number means a write is under way; a reader retries until it sees the same
// even number before and after its copy.
struct Shared {
  std::atomic<std::uint64_t> sequence;
  std::atomic<std::int64_t> previous_bits, target_bits, set_at_ns, settle_ns, waveform;
};
static_assert(std::atomic<std::uint64_t>::is_always_lock_free && std::atomic<std::int64_t>::is_always_lock_free);

std::int64_t bits_of(double v) {
  std::int64_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}
double double_of(std::int64_t b) {
  double v;
  std::memcpy(&v, &b, sizeof v);
  return v;
}

void* map_file(int fd) {
  void* p = mmap(nullptr, sizeof(Shared), PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
  return p == MAP_FAILED ? nullptr : p;
}

}  // namespace

EmulatedLensOpticsWriter::EmulatedLensOpticsWriter(const std::string& path) {
  const int fd = open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) throw Error(path + ": cannot create the emulated lens's state file: " + std::strerror(errno));
  const bool sized = ftruncate(fd, sizeof(Shared)) == 0;
  map_ = sized ? map_file(fd) : nullptr;
  const int saved = errno;
  close(fd);
  if (!map_) throw Error(path + ": cannot map the emulated lens's state file: " + std::strerror(saved));
}

EmulatedLensOpticsWriter::~EmulatedLensOpticsWriter() { munmap(map_, sizeof(Shared)); }

void EmulatedLensOpticsWriter::publish(const EmulatedLensOptics& o) {
  auto* s = static_cast<Shared*>(map_);
  std::uint64_t seq = s->sequence.load(std::memory_order_relaxed);
  if (seq % 2) ++seq;  // a writer that died mid-write: start from even
  s->sequence.store(seq + 1, std::memory_order_relaxed);
  std::atomic_thread_fence(std::memory_order_release);
  s->previous_bits.store(bits_of(o.previous_dpt), std::memory_order_relaxed);
  s->target_bits.store(bits_of(o.target_dpt), std::memory_order_relaxed);
  s->set_at_ns.store(std::chrono::duration_cast<std::chrono::nanoseconds>(o.set_at.time_since_epoch()).count(),
                     std::memory_order_relaxed);
  s->settle_ns.store(o.settle.count(), std::memory_order_relaxed);
  s->waveform.store(o.waveform ? 1 : 0, std::memory_order_relaxed);
  s->sequence.store(seq + 2, std::memory_order_release);
}

EmulatedLensOpticsReader::~EmulatedLensOpticsReader() {
  if (map_) munmap(map_, sizeof(Shared));
}

std::optional<EmulatedLensOptics> EmulatedLensOpticsReader::read() {
  if (!map_) {
    const int fd = open(path_.c_str(), O_RDWR | O_CLOEXEC);
    if (fd < 0) return std::nullopt;
    struct stat st {};
    const bool whole = fstat(fd, &st) == 0 && st.st_size >= static_cast<off_t>(sizeof(Shared));
    map_ = whole ? map_file(fd) : nullptr;
    close(fd);
    if (!map_) return std::nullopt;
  }
  const auto* s = static_cast<const Shared*>(map_);
  for (int attempt = 0; attempt < 1000; ++attempt) {
    const std::uint64_t before = s->sequence.load(std::memory_order_acquire);
    if (before == 0) return std::nullopt;  // created, never written
    if (before % 2) continue;
    EmulatedLensOptics o;
    o.previous_dpt = double_of(s->previous_bits.load(std::memory_order_relaxed));
    o.target_dpt = double_of(s->target_bits.load(std::memory_order_relaxed));
    o.set_at =
        std::chrono::steady_clock::time_point(std::chrono::nanoseconds(s->set_at_ns.load(std::memory_order_relaxed)));
    o.settle = std::chrono::nanoseconds(s->settle_ns.load(std::memory_order_relaxed));
    o.waveform = s->waveform.load(std::memory_order_relaxed) != 0;
    std::atomic_thread_fence(std::memory_order_acquire);
    if (s->sequence.load(std::memory_order_relaxed) == before) return o;
  }
  return std::nullopt;  // a writer stuck mid-write: fall back to DDS
}

}  // namespace focusdepth
