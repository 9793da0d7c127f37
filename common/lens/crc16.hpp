#pragma once
// CRC-16/ARC, the checksum of the Lens Driver 4 protocol: reflected polynomial 0xA001, initial value 0, no final
// XOR. On the wire it follows the payload low byte first.
#include <cstdint>
#include <span>

namespace focusdepth {

std::uint16_t crc16_arc(std::span<const std::uint8_t> bytes);

}  // namespace focusdepth
