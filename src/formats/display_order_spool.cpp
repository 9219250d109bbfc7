// SPDX-License-Identifier: MIT
#include "formats/display_order_spool.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <utility>

#include "io/unlinked_temporary.hpp"
#include "wardtone/core/errors.hpp"

namespace wardtone::formats {

DisplayOrderSpool::DisplayOrderSpool(std::string subject, std::int64_t width, std::int64_t height,
                                     std::size_t pixel_bytes, std::size_t memory_bytes)
    : subject_(std::move(subject)), width_(width), height_(height), pixel_bytes_(pixel_bytes) {
  // Compared in floating point: a header's sides may multiply past 64 bits.
  const double bytes = static_cast<double>(width) * static_cast<double>(height) * static_cast<double>(pixel_bytes);
  if (bytes <= static_cast<double>(memory_bytes))
    memory_.reset(static_cast<std::size_t>(bytes));
  else
    descriptor_ = io::unlinked_temporary(subject_, "to put the picture in display order");
}

DisplayOrderSpool::DisplayOrderSpool(DisplayOrderSpool&& other) noexcept
    : subject_(std::move(other.subject_)),
      width_(other.width_),
      height_(other.height_),
      pixel_bytes_(other.pixel_bytes_),
      memory_(std::move(other.memory_)),
      descriptor_(std::exchange(other.descriptor_, -1)) {}

DisplayOrderSpool& DisplayOrderSpool::operator=(DisplayOrderSpool&& other) noexcept {
  if (this != &other) {
    if (descriptor_ >= 0) ::close(descriptor_);
    subject_ = std::move(other.subject_);
    width_ = other.width_;
    height_ = other.height_;
    pixel_bytes_ = other.pixel_bytes_;
    memory_ = std::move(other.memory_);
    descriptor_ = std::exchange(other.descriptor_, -1);
  }
  return *this;
}

DisplayOrderSpool::~DisplayOrderSpool() {
  if (descriptor_ >= 0) ::close(descriptor_);
}

std::uint64_t DisplayOrderSpool::offset_of(std::int64_t x, std::int64_t y) const {
  if (x < 0 || y < 0 || x > width_ || y >= height_) throw std::logic_error("display order spool: outside the picture");
  return (static_cast<std::uint64_t>(y) * static_cast<std::uint64_t>(width_) + static_cast<std::uint64_t>(x)) *
         pixel_bytes_;
}

void DisplayOrderSpool::put(std::int64_t x, std::int64_t y, std::span<const unsigned char> pixels) {
  if (pixels.size() % pixel_bytes_ != 0 || x + static_cast<std::int64_t>(pixels.size() / pixel_bytes_) > width_)
    throw std::logic_error("display order spool: put past the row");
  std::uint64_t offset = offset_of(x, y);
  if (in_memory()) {
    std::memcpy(memory_.data() + offset, pixels.data(), pixels.size());
    return;
  }
  for (std::size_t done = 0; done < pixels.size();) {
    const ssize_t put = ::pwrite(descriptor_, pixels.data() + done, pixels.size() - done,
                                 static_cast<off_t>(offset + done));
    if (put < 0) {
      if (errno == EINTR) continue;
      throw IoError(subject_, std::string("cannot write the temporary file that puts the picture in display order: ") +
                                  std::strerror(errno));
    }
    done += static_cast<std::size_t>(put);
  }
}

void DisplayOrderSpool::get(std::int64_t y, std::span<unsigned char> out) {
  const std::size_t row_bytes = static_cast<std::size_t>(width_) * pixel_bytes_;
  if (out.size() % row_bytes != 0 || y + static_cast<std::int64_t>(out.size() / row_bytes) > height_)
    throw std::logic_error("display order spool: get past the last row");
  read_at(offset_of(0, y), out);
}

void DisplayOrderSpool::get(std::int64_t x, std::int64_t y, std::span<unsigned char> pixels) {
  if (pixels.size() % pixel_bytes_ != 0 || x + static_cast<std::int64_t>(pixels.size() / pixel_bytes_) > width_)
    throw std::logic_error("display order spool: get past the row");
  read_at(offset_of(x, y), pixels);
}

void DisplayOrderSpool::read_at(std::uint64_t offset, std::span<unsigned char> out) {
  if (in_memory()) {
    std::memcpy(out.data(), memory_.data() + offset, out.size());
    return;
  }
  for (std::size_t done = 0; done < out.size();) {
    const ssize_t got = ::pread(descriptor_, out.data() + done, out.size() - done, static_cast<off_t>(offset + done));
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0)
      throw IoError(subject_, std::string("cannot read back the temporary file that puts the picture in display order: ") +
                                  (got < 0 ? std::strerror(errno) : "it ends early"));
    done += static_cast<std::size_t>(got);
  }
}

}  // namespace wardtone::formats
