// Lens Driver 4 replies: the first byte picks the request (and the firmware type for power encoding), the rest is
// what the device answered. check_reply, then the request's parser; the parsers also get unchecked data of any
// length, as a bug in check_reply would hand them.
#include <functional>
#include <vector>

#include "fuzz_support.hpp"
#include "lens/lens_protocol.hpp"

namespace {

using namespace focusdepth;
using Data = std::span<const std::uint8_t>;

struct Exchange {
  LensRequest request;
  std::function<void(Data, LensFirmware)> parse;
};

const std::vector<Exchange>& exchanges() {
  static const std::vector<Exchange> all{
      {firmware_type_request(), [](Data d, LensFirmware) { parse_firmware_type(d); }},
      {firmware_version_request(), [](Data d, LensFirmware) { (void)parse_firmware_version(d).to_string(); }},
      {device_id_request(), [](Data d, LensFirmware) { parse_ascii8(d); }},
      {serial_number_request(), [](Data d, LensFirmware) { parse_ascii8(d); }},
      {focal_power_mode_request(),
       [](Data d, LensFirmware f) { (void)describe_lens_status(parse_focal_power_range(d, f).status); }},
      {query_mode_request(), [](Data d, LensFirmware) { parse_mode(d); }},
      {read_focal_power_request(), [](Data d, LensFirmware f) { parse_focal_power(d, f); }},
      {temperature_request(), [](Data d, LensFirmware) { parse_temperature(d); }},
      {temperature_limits_request(20.0, 40.0), [](Data d, LensFirmware f) {
         const FocalPowerRange r = parse_focal_power_range(d, f);
         check_lens_status(r.status, "PwTA");
       }},
  };
  return all;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const auto& all = exchanges();
  const Exchange& x = all[(data[0] & 0x0F) % all.size()];
  static const LensFirmware firmwares[] = {LensFirmware::A, LensFirmware::B, LensFirmware::C, LensFirmware::E,
                                           LensFirmware::F};
  const LensFirmware firmware = firmwares[(data[0] >> 4) % 5];
  const Data reply(data + 1, size - 1);
  fuzz::refuse_or_accept([&] {
    const LensBytes checked = check_reply(x.request, reply);
    x.parse(checked, firmware);
  });
  fuzz::refuse_or_accept([&] { x.parse(reply, firmware); });
  fuzz::refuse_or_accept([&] { (void)hex_bytes(reply); });
  return 0;
}
