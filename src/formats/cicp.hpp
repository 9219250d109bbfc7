// SPDX-License-Identifier: MIT
#pragma once

// The display's description as ITU-T H.273 code points (CICP), which PNG's
// cICP chunk, AVIF and JPEG XL's colour encodings share: one place that
// knows the numbers.

#include <cstdint>
#include <optional>

#include "wardtone/core/display.hpp"

namespace wardtone::detail {

struct Cicp {
  std::uint8_t primaries = 1;  // 1 BT.709, 9 BT.2020, 12 Display P3 (SMPTE EG 432-1)
  std::uint8_t transfer = 13;  // 13 sRGB, 8 linear, 16 PQ, 18 HLG
  std::uint8_t matrix = 0;     // RGB: no YCbCr matrix
  std::uint8_t full_range = 1;
};

inline bool same_primaries(const Primaries& a, const Primaries& b) {
  auto same = [](Chromaticity p, Chromaticity q) { return p.x == q.x && p.y == q.y; };
  return same(a.red, b.red) && same(a.green, b.green) && same(a.blue, b.blue) && same(a.white, b.white);
}

// nullopt where H.273 has no code for the primaries or the curve (a pure
// gamma other than the sRGB curve).
inline std::optional<Cicp> cicp_of(const DisplayEncoding& encoding) {
  if (!encoding.icc_profile.empty()) return std::nullopt;  // a measured display: its profile says it
  Cicp cicp;
  if (same_primaries(encoding.primaries, srgb_primaries))
    cicp.primaries = 1;
  else if (same_primaries(encoding.primaries, bt2020_primaries))
    cicp.primaries = 9;
  else if (same_primaries(encoding.primaries, display_p3_primaries))
    cicp.primaries = 12;
  else
    return std::nullopt;
  switch (encoding.transfer.kind) {
    case TransferFunction::Kind::srgb: cicp.transfer = 13; break;
    case TransferFunction::Kind::linear: cicp.transfer = 8; break;
    case TransferFunction::Kind::pq: cicp.transfer = 16; break;
    case TransferFunction::Kind::hlg: cicp.transfer = 18; break;
    case TransferFunction::Kind::gamma: return std::nullopt;
  }
  return cicp;
}

// Whether the display is more than the sRGB display that sRGB, gAMA and
// cHRM chunks, JFIF and untagged files describe: those outputs stay as they
// always were.
inline bool beyond_srgb(const DisplayEncoding& encoding) {
  return !encoding.icc_profile.empty() || !same_primaries(encoding.primaries, srgb_primaries) || encoding.transfer.kind == TransferFunction::Kind::pq ||
         encoding.transfer.kind == TransferFunction::Kind::hlg;
}

}  // namespace wardtone::detail
