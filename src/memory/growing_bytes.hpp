// SPDX-License-Identifier: MIT
// Output bytes that grow keeping what they hold and are never zero-filled.
// A compressor writes each byte once; std::vector's resize wrote every byte
// first, and faulted in pages that the compressed output never reaches
// (a PNG strip's chunk is sized for the strip uncompressed: a sixth of a
// 1 Mpx run's page faults).
#pragma once

#include <cstddef>
#include <cstring>
#include <memory>

namespace wardtone::memory {

class GrowingBytes {
 public:
  unsigned char* data() { return bytes_.get(); }
  const unsigned char* data() const { return bytes_.get(); }
  std::size_t size() const { return size_; }

  // At least `count` bytes, the first size() kept, the rest unspecified.
  // Throws std::bad_alloc, leaving the bytes as they were.
  void grow_to(std::size_t count) {
    if (count <= size_) return;
    std::unique_ptr<unsigned char[]> grown(new unsigned char[count]);
    if (size_ > 0) std::memcpy(grown.get(), bytes_.get(), size_);
    bytes_ = std::move(grown);
    size_ = count;
  }

 private:
  std::unique_ptr<unsigned char[]> bytes_;
  std::size_t size_ = 0;
};

}  // namespace wardtone::memory
