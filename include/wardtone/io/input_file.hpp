// SPDX-License-Identifier: MIT
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <sys/types.h>

namespace wardtone {

/// The most bytes of a stream (standard input, a FIFO, a character device)
/// that InputFile::open copies to a temporary file for a picture of at most
/// `max_pixels` pixels (ReaderOptions::max_pixels): 32 bytes a pixel, which
/// holds four 32-bit float channels (float RGBA TIFF or OpenEXR, the widest
/// that the readers decode) with as much again for OpenEXR's per-line tables
/// in a picture one pixel wide or for channels the readers leave out, plus
/// 64 MiB for headers and metadata. Saturates instead of overflowing; zero or
/// negative counts get the 64 MiB alone.
inline constexpr std::uint64_t spool_bytes_per_pixel = 32;
inline constexpr std::uint64_t spool_header_allowance = std::uint64_t{64} << 20;
constexpr std::uint64_t spool_limit_for(std::int64_t max_pixels) {
  if (max_pixels <= 0) return spool_header_allowance;
  const auto pixels = static_cast<std::uint64_t>(max_pixels);
  constexpr std::uint64_t most = std::numeric_limits<std::uint64_t>::max();
  if (pixels > (most - spool_header_allowance) / spool_bytes_per_pixel) return most;
  return pixels * spool_bytes_per_pixel + spool_header_allowance;
}
/// What open() copies of a stream when not told: 64 GiB (a float RGBA picture
/// of 2^32 pixels). An endless stream (/dev/zero) then ends in LimitExceeded,
/// or sooner in an IoError when the temporary folder fills; the temporary is
/// unlinked from the start, so its space comes back when the input closes.
inline constexpr std::uint64_t default_spool_limit = std::uint64_t{64} << 30;
/// How long open() waits for a process to open a FIFO for writing, and for a
/// character device to have something to read.
inline constexpr std::chrono::milliseconds default_writer_wait{10'000};
/// Sees a stream's first bytes (stream_check_bytes of them, fewer when it
/// ends sooner) before the rest is spooled, and throws to stop there: a
/// stream that is no picture (/dev/zero, a text file) is refused on its
/// first bytes, not after copying up to the spool limit.
using StreamStartCheck = std::function<void(std::span<const unsigned char> first_bytes)>;
inline constexpr std::size_t stream_check_bytes = 4096;

/// A read-only, buffered, seekable input. The file is never opened for writing.
///
/// Standard input ("-"), a FIFO or a character device is spooled to an
/// unlinked temporary file (in $TMPDIR, else /tmp) first, so that every reader
/// may read its input twice instead of holding the picture. Spooling stops
/// with LimitExceeded, naming the input, once the stream passes `spool_limit`
/// bytes (standard input that is a regular file is finite and not limited).
/// Nothing waits forever to begin: a FIFO or a device is opened without
/// blocking; a FIFO that no process opens for writing within `writer_wait` is
/// an IoError ("no process is writing to the FIFO"), and so is a device with
/// nothing to read within it. Once a writer is there, reading waits for it as
/// long as it keeps the FIFO open. Standard input that is closed is an
/// IoError ("standard input is closed").
class InputFile {
 public:
  /// The buffer's size: reads of this many bytes or more, when the buffer is
  /// used up, go straight to their destination.
  static constexpr std::size_t buffer_bytes = std::size_t{1} << 18;

  static InputFile open(const std::string& path, std::uint64_t spool_limit = default_spool_limit,
                        std::chrono::milliseconds writer_wait = default_writer_wait,
                        const StreamStartCheck& check_start = {});
  /// Treats `bytes` as the file (tests, fuzzing); no copy is made.
  static InputFile from_memory(std::string name, const void* bytes, std::size_t size);

  /// Another reader of the same bytes, with a position and a buffer of its
  /// own, for decoding parts of a file on several threads at once (a file's
  /// descriptor is duplicated; reads never move a shared offset).
  InputFile duplicate() const;

  InputFile(InputFile&&) noexcept;
  InputFile& operator=(InputFile&&) noexcept;
  ~InputFile();

  const std::string& name() const { return name_; }
  std::uint64_t size() const { return size_; }
  std::uint64_t position() const { return buffer_start_ + cursor_; }
  bool at_end() { return position() >= size_; }

  void seek(std::uint64_t offset);

  /// Next byte, or -1 at the end of the file.
  int get() {
    if (cursor_ < filled_) return buffer_[cursor_++];
    return refill_and_get();
  }

  /// Reads up to `count` bytes; returns how many were read (short only at the end).
  std::size_t read(void* destination, std::size_t count);

  /// Reads up to `count` bytes at `offset` (short only past the end of the
  /// file as it was opened) without the position or the buffer, so that
  /// several threads may each read a part of the file at once. A file that
  /// has become shorter since is an IoError.
  std::size_t read_range(void* destination, std::size_t count, std::uint64_t offset) const;

  /// The next bytes without consuming them, contiguous, for decoders that
  /// parse faster from memory than byte by byte: up to `count`, fewer at the
  /// end of the file or past the buffer (buffer_bytes). Valid until the next call
  /// that reads, peeks or seeks; skip() then consumes what was used.
  std::span<const unsigned char> peek(std::size_t count);
  void skip(std::size_t count) { seek(position() + count); }

  /// Device and inode, to refuse an output that would overwrite this input;
  /// zero for memory inputs.
  dev_t device() const { return device_; }
  ino_t inode() const { return inode_; }

 private:
  InputFile() = default;
  int refill_and_get();
  void refill();
  std::size_t read_past_buffer(unsigned char* destination, std::size_t count);
  std::size_t read_at(unsigned char* destination, std::size_t count, std::uint64_t offset) const;

  std::string name_;
  int descriptor_ = -1;
  std::uint64_t size_ = 0;
  dev_t device_ = 0;
  ino_t inode_ = 0;

  const unsigned char* memory_ = nullptr;  ///< set for memory inputs
  std::unique_ptr<unsigned char[]> storage_;
  const unsigned char* buffer_ = nullptr;
  std::uint64_t buffer_start_ = 0;  ///< file offset of buffer_[0]
  std::size_t filled_ = 0;
  std::size_t cursor_ = 0;
};

}  // namespace wardtone
