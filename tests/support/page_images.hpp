// SPDX-License-Identifier: MIT
#pragma once

#include <string>
#include <vector>

namespace wardtone::testing {

// Independent of the encoder under test: a table-free decoder that rejects
// anything outside the standard alphabet. Throws std::runtime_error.
std::string base64_decode(const std::string& text);

// One <img> of a wardtone page: its data: URI payload, size and alt text.
struct PageImage {
  std::string data;  // base64 payload
  int width = 0, height = 0;
  std::string alt;
};

// Every embedded PNG of the page, in page order.
std::vector<PageImage> page_images(const std::string& page);

}  // namespace wardtone::testing
