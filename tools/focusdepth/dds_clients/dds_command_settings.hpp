#pragma once
// The DDS settings every DDS subcommand (record, replay) starts its participant with: the one rule for where they
// come from, so `focusdepth record --config X` and `focusdepth replay --config X` join the same domain.
#include <optional>
#include <stdexcept>
#include <string>

#include "dds/dds_settings.hpp"
#include "program/log.hpp"
#include "program/stop_signal.hpp"

namespace focusdepth {

// The `dds:` section of the deployment file `config` when given; otherwise deploy/dds/local.xml of the source tree
// (or FOCUSDEPTH_DDS_PROFILE / FOCUSDEPTH_DDS_DOMAIN). Throws ConfigError naming the file and key. The
// deployment's `security:` block applies with the tool's own identity (its participant name: record, replay,
// depth_maps), never the `identity:` the file may give its service; without a deployment, security is on only
// with FOCUSDEPTH_DDS_SECURITY_DIR.
DdsSettings command_dds_settings(const std::optional<std::string>& config);

// How often a sender (replay, replay --mcap) builds its DDS side, each time with a new participant (new GUID, new
// handshakes), when its readers are not discovered in time: Fast DDS 2.9's security handshake between two
// participants sometimes never completes (docs/platform-notes.md, "Security").
inline constexpr int kDiscoveryAttempts = 2;

// A sender's DDS side from make() (a pointer), kept once discover(side) returns; discover throws std::runtime_error
// saying what did not come. Up to kDiscoveryAttempts sides, the failed one gone before the next joins; the last
// attempt's error is rethrown.
template <class Make, class Discover>
auto discover_with_new_participants(const Make& make, const Discover& discover) {
  for (int attempt = 1;; ++attempt) {
    auto side = make();
    try {
      discover(*side);
      return side;
    } catch (const std::runtime_error& e) {
      if (attempt == kDiscoveryAttempts || stop_requested()) throw;
      log_printf(LogLevel::warn, "focusdepth replay: %s; trying again with a new participant", e.what());
    }
  }
}

}  // namespace focusdepth
