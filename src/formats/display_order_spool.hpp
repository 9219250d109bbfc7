// SPDX-License-Identifier: MIT
// A picture's pixels put into display order once, for readers whose file
// order crosses display rows (Radiance's x-major and bottom-up orders, TIFF
// orientations 5 to 8). Assembling each band of display rows from such a
// file means decoding the whole file again for every band, which is
// quadratic in the picture's size (a 16384² x-major picture took 59 s
// instead of 7.7). Decoded once into this spool, every pass then reads rows
// in order. The pixels stay in memory when they fit `memory_bytes`, else go
// to an unlinked temporary file: memory stays bounded, the disk holds the
// picture at the reader's compact pixel size (4 bytes for RGBE).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "memory/page_buffer.hpp"

namespace wardtone::formats {

class DisplayOrderSpool {
 public:
  DisplayOrderSpool() = default;
  // `subject` names the input in errors; pixels are `pixel_bytes` each.
  DisplayOrderSpool(std::string subject, std::int64_t width, std::int64_t height, std::size_t pixel_bytes,
                    std::size_t memory_bytes);
  DisplayOrderSpool(DisplayOrderSpool&&) noexcept;
  DisplayOrderSpool& operator=(DisplayOrderSpool&&) noexcept;
  ~DisplayOrderSpool();

  bool in_memory() const { return descriptor_ < 0; }

  // Stores pixels.size() / pixel_bytes pixels of display row y from column x.
  void put(std::int64_t x, std::int64_t y, std::span<const unsigned char> pixels);
  // Reads display rows [y, y + out.size() / row bytes) into out.
  void get(std::int64_t y, std::span<unsigned char> out);
  // Reads back what put(x, y, ...) stored, for a picture put in more than
  // one pass (a TIFF's separate planes, one pass each).
  void get(std::int64_t x, std::int64_t y, std::span<unsigned char> pixels);

 private:
  std::uint64_t offset_of(std::int64_t x, std::int64_t y) const;
  void read_at(std::uint64_t offset, std::span<unsigned char> out);

  std::string subject_;
  std::int64_t width_ = 0, height_ = 0;
  std::size_t pixel_bytes_ = 0;
  memory::PageBuffer<unsigned char> memory_;  // when the picture fits memory_bytes
  int descriptor_ = -1;                       // else the temporary file
};

}  // namespace wardtone::formats
