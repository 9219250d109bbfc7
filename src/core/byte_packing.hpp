// SPDX-License-Identifier: MIT
#pragma once

// Plain values in and out of a byte buffer, host byte order: the states that
// statistics send between processes (LuminanceStatistics, BlockStatistics).

#include <cstdint>
#include <cstring>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace wardtone::packing {

template <typename T>
void put(std::vector<std::uint8_t>& out, const T& value) {
  // resize and memcpy rather than insert: GCC 12 warns falsely about
  // insert's memmove (-Wstringop-overflow).
  const std::size_t at = out.size();
  out.resize(at + sizeof(T));
  std::memcpy(out.data() + at, &value, sizeof(T));
}

inline void put_bytes(std::vector<std::uint8_t>& out, std::span<const std::uint8_t> bytes) {
  const std::size_t at = out.size();
  out.resize(at + bytes.size());
  if (!bytes.empty()) std::memcpy(out.data() + at, bytes.data(), bytes.size());
}

/// The next value of `in`, which moves past it; `owner` names the caller
/// in the std::invalid_argument thrown when the bytes end early.
template <typename T>
T take(std::span<const std::uint8_t>& in, const char* owner) {
  if (in.size() < sizeof(T)) throw std::invalid_argument(std::string(owner) + ": the bytes end early");
  T value;
  std::memcpy(&value, in.data(), sizeof(T));
  in = in.subspan(sizeof(T));
  return value;
}

}  // namespace wardtone::packing
