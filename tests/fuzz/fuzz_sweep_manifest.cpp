// SWEEP.yaml as `focusdepth depth`/`replay` read it: SweepManifest::load (a file, so that relative frame paths
// resolve against its folder as in real use).
#include <cstdio>

#include "fuzz_support.hpp"
#include "io/sweep_manifest.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace focusdepth;
  static fuzz::InputFile file("SWEEP.yaml");
  // Frame files next to it, so that a manifest naming them gets past the existence check to everything after it.
  static const bool frames = [] {
    for (int i = 1; i <= 10; ++i) {
      char name[32];
      std::snprintf(name, sizeof name, "frame_%03d.png", i);
      std::ofstream(file.dir() / name).put('\0');
    }
    return true;
  }();
  (void)frames;
  const std::string& path = file.write(data, size);
  fuzz::refuse_or_accept([&] {
    SweepManifest m = SweepManifest::load(path);
    (void)m.distances_m();
    (void)m.stamps_ns();
    for (std::size_t i = 0; i < m.frames.size(); ++i) (void)m.frame_label(i);
  });
  return 0;
}
