#include "lens/emulated_lens_transport.hpp"

namespace focusdepth {

void EmulatedLensTransport::write(std::span<const std::uint8_t> bytes) {
  ++writes_;
  const LensBytes reply = lens_.receive(bytes);
  inbox_.insert(inbox_.end(), reply.begin(), reply.end());
}

std::size_t EmulatedLensTransport::read(std::span<std::uint8_t> out, std::chrono::milliseconds) {
  std::size_t n = 0;
  while (n < out.size() && !inbox_.empty()) {
    out[n++] = inbox_.front();
    inbox_.pop_front();
  }
  return n;
}

}  // namespace focusdepth
