#pragma once
// SWEEP.yaml: the one description of a recorded or rendered focal sweep that every tool reads and writes.
//
//   frames:                                  # ≥ 3 frames; sweep order is ascending `index`
//     - {file: frame_001.png, index: 1, focus_distance_m: 0.50, stamp_ns: 1797142200000000000}
//     - {file: frame_002.png, index: 2, focus_distance_m: 0.55, stamp_ns: 1797142200005100000}
//     ...
//   optics: {focal_length_mm: 25.2, ...}     # optional, OpticsParams keys
//
// `file` is relative to the yaml's folder (or absolute); `index` is a unique positive integer; `focus_distance_m` is
// given for every frame or for none, positive, without duplicates and strictly monotonic along the sweep (near→far or
// far→near). Without distances depth comes out in frame-index units. `stamp_ns` (optional, every frame or none) is
// when the frame was taken, ns since the Unix epoch (a recording's FocalFrame stamps), non-decreasing along the
// sweep: `focusdepth replay --original-rate` paces by it. Unknown keys are rejected.
#include <cstdint>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "optics/optics_params.hpp"

namespace focusdepth {

struct SweepFrame {
  std::string file;
  int index = 0;
  std::optional<double> focus_distance_m;
  std::optional<std::int64_t> stamp_ns = std::nullopt;  // when the frame was taken (recorded sweeps); the
                                                        // initializer keeps 3-member aggregate inits warning-free
};

struct SweepManifest {
  std::string path;  // the yaml file; frame files are relative to its folder
  std::vector<SweepFrame> frames;  // sweep order (ascending index); frames[i] is plane i + 1
  std::optional<OpticsParams> optics;

  // Reads and validates; throws InputError/ConfigError naming the file and the frame (position, file name) or key.
  // Also checks that every frame file exists.
  static SweepManifest load(const std::string& path);
  // Writes atomically (temporary file + rename). Frame file names are written as they are.
  void save(const std::string& path) const;
  // validate() as load() does it, for a manifest built in memory (not the file-existence check).
  void validate() const;

  std::string frame_path(std::size_t i) const;  // folder of `path` joined with frames[i].file
  std::string frame_label(std::size_t i) const;  // "frame 3 (frame_003.png)" for messages
  bool has_distances() const;
  std::vector<double> distances_m() const;  // in sweep order; empty when has_distances() is false
  bool has_stamps() const;
  std::vector<std::int64_t> stamps_ns() const;  // in sweep order; empty when has_stamps() is false
};

}  // namespace focusdepth
