#pragma once
// `focusdepth record --mcap FILE`: the whole system's topics into one MCAP file (dds_cmd_record_mcap.cpp).
#include <string>
#include <vector>

namespace focusdepth {

// The record command's run() when --mcap is given: same arguments, its own options (see its usage).
int run_record_mcap(const std::vector<std::string>& args);

}  // namespace focusdepth
