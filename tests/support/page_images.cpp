// SPDX-License-Identifier: MIT
#include "support/page_images.hpp"

#include <cstdint>
#include <regex>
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

std::vector<PageImage> page_images(const std::string& page) {
  static const std::regex tag(
      R"re(<img src="data:image/png;base64,([A-Za-z0-9+/=]*)" width="(\d+)" height="(\d+)" alt="([^"]*)">)re");
  std::vector<PageImage> images;
  for (auto it = std::sregex_iterator(page.begin(), page.end(), tag); it != std::sregex_iterator(); ++it)
    images.push_back({(*it)[1], std::stoi((*it)[2]), std::stoi((*it)[3]), (*it)[4]});
  return images;
}

}  // namespace wardtone::testing
