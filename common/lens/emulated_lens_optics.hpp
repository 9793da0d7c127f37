#pragma once
// Where the emulated lens's focal power physically is, shared with the simulated camera through a small file on
// the same host (a seqlock in a shared mapping; the path in FOCUSDEPTH_SIM_LENS_STATE).
//
// Why: a real camera sees the lens itself. The fake camera otherwise learns the power from LensState over DDS, the
// very sample acquisition triggers on, so on a starved machine the trigger could arrive first and a frame was
// rendered at the previous plane (a sweep's 2 m object read as 2.28 m). With this channel the frame is rendered
// at the power the emulated lens has at the moment of the exposure, settle time included; DDS stays the fallback
// (a lens behind umockdev, or no channel configured).
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>

namespace focusdepth {

inline constexpr const char* kEmulatedLensOpticsEnv = "FOCUSDEPTH_SIM_LENS_STATE";

// The stepped drive's state, as EmulatedLens models it: the old power until settle has passed since set_at.
struct EmulatedLensOptics {
  double previous_dpt = 0, target_dpt = 0;
  std::chrono::steady_clock::time_point set_at{};
  std::chrono::nanoseconds settle{0};
  bool waveform = false;  // the triangle runs: the camera follows its LensState waveform instead

  double power_at(std::chrono::steady_clock::time_point t) const {
    return t - set_at >= settle ? target_dpt : previous_dpt;
  }
};

// The lens emulator's side: creates (or takes over) the file and publishes each change.
class EmulatedLensOpticsWriter {
 public:
  explicit EmulatedLensOpticsWriter(const std::string& path);  // throws Error naming the path
  ~EmulatedLensOpticsWriter();
  EmulatedLensOpticsWriter(const EmulatedLensOpticsWriter&) = delete;
  EmulatedLensOpticsWriter& operator=(const EmulatedLensOpticsWriter&) = delete;
  void publish(const EmulatedLensOptics& optics);

 private:
  void* map_ = nullptr;
};

// The camera's side: opens the file when it appears (the emulator may start later or restart), never throws.
class EmulatedLensOpticsReader {
 public:
  explicit EmulatedLensOpticsReader(std::string path) : path_(std::move(path)) {}
  ~EmulatedLensOpticsReader();
  EmulatedLensOpticsReader(const EmulatedLensOpticsReader&) = delete;
  EmulatedLensOpticsReader& operator=(const EmulatedLensOpticsReader&) = delete;
  // The latest published state; nullopt while there is no file or nothing was published yet.
  std::optional<EmulatedLensOptics> read();

 private:
  std::string path_;
  void* map_ = nullptr;
};

}  // namespace focusdepth
