#pragma once
// A 64-bit value kept as octet[8] in a plain local type (idl/focusdepth_local.idl says why): memcpy in and out,
// which is what makes a misaligned sample well defined.
#include <array>
#include <cstdint>
#include <cstring>

namespace focusdepth {

template <class T>
void store_unaligned(std::array<std::uint8_t, 8>& field, T value) {
  static_assert(sizeof(T) == 8, "a 64-bit field");
  std::memcpy(field.data(), &value, sizeof value);
}

template <class T>
T load_unaligned(const std::array<std::uint8_t, 8>& field) {
  static_assert(sizeof(T) == 8, "a 64-bit field");
  T value;
  std::memcpy(&value, field.data(), sizeof value);
  return value;
}

}  // namespace focusdepth
