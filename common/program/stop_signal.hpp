#pragma once
// SIGINT/SIGTERM ask a program to stop cleanly: a flag its loops poll. The one handler the services (service_main)
// and the `focusdepth` DDS commands share.
#include <csignal>

namespace focusdepth {

void stop_on_signals();                         // installs the handlers for SIGINT and SIGTERM
bool stop_requested();                          // either came since
const volatile std::sig_atomic_t& stop_flag();  // the flag itself, for loops that take it (a node's spin(stop))

}  // namespace focusdepth
