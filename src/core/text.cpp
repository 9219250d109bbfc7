// SPDX-License-Identifier: MIT
// By hand: a validating UTF-8 walk is thirty lines, and the libraries that
// do it (ICU, simdutf) are large or not in Debian 12; nlohmann-json can
// replace bytes while dumping, but HTML and the terminal need the same rule.
#include "wardtone/core/text.hpp"

#include <fmt/format.h>

#include <cstdint>

namespace wardtone {
namespace {

constexpr std::string_view replacement = "\xEF\xBF\xBD";  // U+FFFD

// The length of the well-formed sequence at text[at], or 0.
std::size_t sequence_length(std::string_view text, std::size_t at) {
  const auto byte = [&](std::size_t i) { return static_cast<std::uint8_t>(text[at + i]); };
  const std::uint8_t lead = byte(0);
  if (lead < 0x80) return 1;
  std::size_t length = 0;
  std::uint8_t low = 0x80, high = 0xBF;  // the range of the second byte
  if (lead >= 0xC2 && lead <= 0xDF) {
    length = 2;
  } else if (lead >= 0xE0 && lead <= 0xEF) {
    length = 3;
    if (lead == 0xE0) low = 0xA0;   // overlong
    if (lead == 0xED) high = 0x9F;  // surrogates
  } else if (lead >= 0xF0 && lead <= 0xF4) {
    length = 4;
    if (lead == 0xF0) low = 0x90;   // overlong
    if (lead == 0xF4) high = 0x8F;  // past U+10FFFF
  } else {
    return 0;
  }
  if (at + length > text.size()) return 0;
  if (byte(1) < low || byte(1) > high) return 0;
  for (std::size_t i = 2; i < length; ++i)
    if (byte(i) < 0x80 || byte(i) > 0xBF) return 0;
  return length;
}

}  // namespace

std::string valid_utf8(std::string_view bytes) {
  std::string text;
  text.reserve(bytes.size());
  for (std::size_t at = 0; at < bytes.size();) {
    const std::size_t length = sequence_length(bytes, at);
    if (length == 0) {
      text += replacement;
      ++at;
    } else {
      text.append(bytes.substr(at, length));
      at += length;
    }
  }
  return text;
}

std::string terminal_text(std::string_view bytes) {
  const std::string valid = valid_utf8(bytes);
  std::string text;
  text.reserve(valid.size());
  for (std::size_t at = 0; at < valid.size(); ++at) {
    const auto byte = static_cast<std::uint8_t>(valid[at]);
    if ((byte < 0x20 && byte != '\t') || byte == 0x7F) {
      text += fmt::format("\\x{:02x}", byte);
    } else if (byte == 0xC2 && at + 1 < valid.size() && static_cast<std::uint8_t>(valid[at + 1]) < 0xA0) {
      // U+0080..U+009F, the C1 controls (CSI, OSC ...), as two bytes.
      text += fmt::format("\\u{:04x}", static_cast<std::uint8_t>(valid[at + 1]));
      ++at;
    } else {
      text += valid[at];
    }
  }
  return text;
}

}  // namespace wardtone
