#pragma once
// What a camera stream delivered and lost: Aravis' own statistics, the GigE Vision packet counts, and what the
// driver counted itself. Summable, so a service that reopens a vanished camera reports totals over every stream.
#include <cstdint>
#include <map>
#include <string>

namespace focusdepth {

struct StreamCounters {
  // arv_stream_get_statistics
  std::uint64_t completed = 0;
  std::uint64_t failures = 0;
  std::uint64_t underruns = 0;
  // arv_gv_stream_get_statistics (GigE Vision only; 0 for other transports)
  std::uint64_t resent_packets = 0;
  std::uint64_t missing_packets = 0;
  std::uint64_t resend_requests = 0;  // packet resends asked for (stays 0 with packet_resend off)
  // Counted here
  std::uint64_t grabbed = 0;     // frames returned by grab()
  std::uint64_t timeouts = 0;    // grab() calls that ended without a frame: late or lost frames
  std::uint64_t incomplete = 0;  // buffers popped with a status other than success (skipped)
  std::uint64_t malformed = 0;   // buffers said complete whose image is not the configured one (size, format): skipped
  std::uint64_t flushed = 0;     // whole frames dropped by flush() (stale: exposed before the last trigger)
  std::uint64_t dropped = 0;     // frame-id gaps
  std::uint64_t out_of_order = 0;
  std::map<std::string, std::uint64_t> stream_info;  // every integer statistic the stream exposes, by Aravis' name

  // Adds every counter (stream_info too, by name).
  StreamCounters& operator+=(const StreamCounters& other);
};

}  // namespace focusdepth
