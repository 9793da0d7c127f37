#include "camera/stream_counters.hpp"

namespace focusdepth {

StreamCounters& StreamCounters::operator+=(const StreamCounters& o) {
  completed += o.completed;
  failures += o.failures;
  underruns += o.underruns;
  resent_packets += o.resent_packets;
  missing_packets += o.missing_packets;
  resend_requests += o.resend_requests;
  grabbed += o.grabbed;
  timeouts += o.timeouts;
  incomplete += o.incomplete;
  malformed += o.malformed;
  flushed += o.flushed;
  dropped += o.dropped;
  out_of_order += o.out_of_order;
  for (const auto& [name, value] : o.stream_info) stream_info[name] += value;
  return *this;
}

}  // namespace focusdepth
