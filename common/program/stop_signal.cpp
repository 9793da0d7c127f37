#include "program/stop_signal.hpp"

namespace focusdepth {
namespace {

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

}  // namespace

void stop_on_signals() {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
}

bool stop_requested() { return g_stop != 0; }

const volatile std::sig_atomic_t& stop_flag() { return g_stop; }

}  // namespace focusdepth
