// SPDX-License-Identifier: MIT
#include "support/page_images.hpp"

#include <cstdint>
#include <string>
#include <stdexcept>

namespace wardtone::testing {

std::string base64_decode(const std::string& text) {
  auto value = [](char c) -> int {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    if (c == '+') return 62;
    if (c == '/') return 63;
    throw std::runtime_error(std::string("not base64: ") + c);
  };
  if (text.size() % 4 != 0) throw std::runtime_error("base64 length is not a multiple of 4");
  std::string out;
  for (std::size_t i = 0; i < text.size(); i += 4) {
    int bits = 0, count = 0;
    std::uint32_t group = 0;
    for (std::size_t j = 0; j < 4; ++j) {
      if (text[i + j] == '=') break;
      group = (group << 6) | static_cast<std::uint32_t>(value(text[i + j]));
      bits += 6;
      ++count;
    }
    if (count < 2) throw std::runtime_error("base64 group too short");
    group <<= 24 - bits;
    for (int k = 0; k < count - 1; ++k) out += static_cast<char>((group >> (16 - 8 * k)) & 0xff);
  }
  return out;
}

// Found by hand, not with std::regex: libstdc++'s matcher recurses once a
// character, and a page's real-size image runs to megabytes of base64 (a
// stack overflow under AddressSanitizer).
std::vector<PageImage> page_images(const std::string& page) {
  static const std::string start = "<img src=\"data:image/png;base64,";
  std::vector<PageImage> images;
  auto attribute = [&](std::size_t from, const std::string& name, std::size_t& end) {
    const std::string key = " " + name + "=\"";
    const std::size_t at = page.find(key, from);
    if (at == std::string::npos || at > page.find('>', from)) return std::string();
    const std::size_t value = at + key.size();
    end = page.find('"', value);
    return page.substr(value, end - value);
  };
  for (std::size_t at = page.find(start); at != std::string::npos; at = page.find(start, at + 1)) {
    const std::size_t data = at + start.size();
    const std::size_t data_end = page.find('"', data);
    if (data_end == std::string::npos) break;
    const std::string base64 = page.substr(data, data_end - data);
    if (base64.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/=") !=
        std::string::npos)
      continue;
    // The attributes in the order the page writes them: width, height, alt.
    std::size_t end = data_end;
    const std::string width = attribute(end, "width", end);
    if (width.empty() || page.compare(data_end, 8, "\" width=") != 0) continue;
    const std::string height = attribute(end, "height", end);
    const std::string alt = attribute(end, "alt", end);
    if (height.empty() || page.compare(end, 2, "\">") != 0) continue;
    images.push_back({base64, std::stoi(width), std::stoi(height), alt});
  }
  return images;
}

}  // namespace wardtone::testing
