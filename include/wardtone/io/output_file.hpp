// SPDX-License-Identifier: MIT
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "wardtone/io/byte_sink.hpp"

namespace wardtone {

// An output that appears whole or not at all: bytes go to a temporary file
// beside the destination, which commit() renames into place. Destroyed
// without commit(), it removes the temporary and leaves any existing file
// untouched. "-" writes standard output directly (no atomicity is possible).
//
// Writers whose libraries seek back (libtiff, OpenEXR's offset tables) ask
// for OutputAccess::seekable; standard output is then spooled to an unlinked
// temporary file and copied out on commit().
enum class OutputAccess { sequential, seekable };

// Makes SIGINT and SIGTERM remove every temporary that an OutputFile holds
// before the process ends with that signal. Call once, early in main().
void remove_temporaries_on_interrupt();

class OutputFile final : public ByteSink {
 public:
  explicit OutputFile(std::string path, OutputAccess access = OutputAccess::sequential);
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;
  ~OutputFile();

  const std::string& path() const { return path_; }
  const std::string& name() const override { return path_; }
  void write(const void* bytes, std::size_t count) override;
  // Seekable only when opened with OutputAccess::seekable; tell() works on
  // either, seek() on a sequential output throws std::logic_error.
  bool seekable() const override { return access_ == OutputAccess::seekable; }
  std::uint64_t tell() const override { return file_offset_ + buffer_.size(); }
  void seek(std::uint64_t offset) override;
  void commit();

 private:
  void flush_buffer();
  void copy_spool_to_standard_output();

  std::string path_;
  std::string temporary_path_;
  int descriptor_ = -1;
  OutputAccess access_ = OutputAccess::sequential;
  bool spooled_ = false;  // standard output through a temporary file
  int temporary_slot_ = -1;  // where the interrupt handler finds the temporary
  std::uint64_t file_offset_ = 0;
  bool committed_ = false;
  std::string buffer_;
};

}  // namespace wardtone
