// SPDX-License-Identifier: MIT
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <sys/types.h>

namespace wardtone {

// A read-only, buffered, seekable input. Standard input ("-") is spooled to an
// unlinked temporary file first, so that every reader may read its input twice
// instead of holding the picture. The file is never opened for writing.
class InputFile {
 public:
  static InputFile open(const std::string& path);
  // Treats `bytes` as the file (tests, fuzzing); no copy is made.
  static InputFile from_memory(std::string name, const void* bytes, std::size_t size);

  InputFile(InputFile&&) noexcept;
  InputFile& operator=(InputFile&&) noexcept;
  ~InputFile();

  const std::string& name() const { return name_; }
  std::uint64_t size() const { return size_; }
  std::uint64_t position() const { return buffer_start_ + cursor_; }
  bool at_end() { return position() >= size_; }

  void seek(std::uint64_t offset);

  // Next byte, or -1 at the end of the file.
  int get() {
    if (cursor_ < filled_) return buffer_[cursor_++];
    return refill_and_get();
  }

  // Reads up to `count` bytes; returns how many were read (short only at the end).
  std::size_t read(void* destination, std::size_t count);

  // The next bytes without consuming them, contiguous, for decoders that
  // parse faster from memory than byte by byte: up to `count`, fewer at the
  // end of the file or past the buffer (256 KiB). Valid until the next call
  // that reads, peeks or seeks; skip() then consumes what was used.
  std::span<const unsigned char> peek(std::size_t count);
  void skip(std::size_t count) { seek(position() + count); }

  // Device and inode, to refuse an output that would overwrite this input;
  // zero for memory inputs.
  dev_t device() const { return device_; }
  ino_t inode() const { return inode_; }

 private:
  InputFile() = default;
  int refill_and_get();
  void refill();

  std::string name_;
  int descriptor_ = -1;
  std::uint64_t size_ = 0;
  dev_t device_ = 0;
  ino_t inode_ = 0;

  const unsigned char* memory_ = nullptr;  // set for memory inputs
  std::unique_ptr<unsigned char[]> storage_;
  const unsigned char* buffer_ = nullptr;
  std::uint64_t buffer_start_ = 0;  // file offset of buffer_[0]
  std::size_t filled_ = 0;
  std::size_t cursor_ = 0;
};

}  // namespace wardtone
