#pragma once
// A LensTransport wired straight to an in-process EmulatedLens: what the driver writes, the model answers at once.
// For tests and simulations that need a lens session without a pseudo-terminal.
#include <deque>

#include "lens/emulated_lens.hpp"
#include "lens/lens_transport.hpp"

namespace focusdepth {

class EmulatedLensTransport : public LensTransport {
 public:
  explicit EmulatedLensTransport(EmulatedLens& lens) : lens_(lens) {}

  void write(std::span<const std::uint8_t> bytes) override;
  // Returns what the model has sent so far; never waits (the model answers during write()).
  std::size_t read(std::span<std::uint8_t> out, std::chrono::milliseconds timeout) override;
  void discard_input() override { inbox_.clear(); }
  std::string describe() const override { return "emulated"; }
  int writes() const { return writes_; }

 private:
  EmulatedLens& lens_;
  std::deque<std::uint8_t> inbox_;
  int writes_ = 0;
};

}  // namespace focusdepth
