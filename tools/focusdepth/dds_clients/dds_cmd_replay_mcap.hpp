#pragma once
// `focusdepth replay --mcap FILE`: a record --mcap recording's sweeps published again (dds_cmd_replay_mcap.cpp).
#include <string>
#include <vector>

namespace focusdepth {

// The replay command's run() when --mcap is given: same arguments, its own options (see its usage).
int run_replay_mcap(const std::vector<std::string>& args);

}  // namespace focusdepth
