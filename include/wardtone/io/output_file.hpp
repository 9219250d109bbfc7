// SPDX-License-Identifier: MIT
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "wardtone/io/byte_sink.hpp"

namespace wardtone {

/// An output that appears whole or not at all, where the destination allows.
///
/// A regular file (or a name that does not exist yet): bytes go to a temporary
/// file in the destination's folder, which commit() renames into place. A
/// symbolic link is written through: the file it names is replaced, in that
/// file's folder, and the link is kept.
/// Destroyed without commit(), it removes the temporary and leaves any
/// existing file untouched. The temporary is named "NAME.wardtone-XXXXXX"
/// beside NAME, or ".wardtone-XXXXXX" when that name would be too long for
/// the file system (a destination name near NAME_MAX). When the destination
/// exists, commit() gives the new file the old file's permission bits. It
/// replaces the name, not the file: other hard links to the old file keep
/// the old content, and the new file belongs to whoever ran the conversion.
///
/// "-", a character device (/dev/null, a terminal) or a FIFO: written
/// directly, never replaced by a regular file. No atomicity is possible
/// there: bytes written before a failure have already gone, and a consumer
/// sees a partial stream. A FIFO that no process reads is an IoError at
/// once rather than a wait. A socket or a block device is refused (IoError).
///
/// Writers whose libraries seek back (libtiff, OpenEXR's offset tables) ask
/// for OutputAccess::seekable; standard output, a character device or a FIFO
/// is then spooled to an unlinked temporary file (in $TMPDIR, else /tmp) and
/// copied out on commit(), so nothing reaches it before the picture is whole.
enum class OutputAccess { sequential, seekable };

/// Signal handling for a process that writes OutputFiles. Call once, early in
/// main().
///  - SIGINT, SIGTERM, SIGHUP: remove every temporary that an OutputFile holds,
///    then end the process with that signal (default action, re-raised).
///    A signal that was ignored when the process started (nohup, a
///    background job) stays ignored.
///  - SIGPIPE and SIGXFSZ are ignored, so that writing to a closed pipe or
///    past `ulimit -f` fails with EPIPE or EFBIG instead of killing the
///    process silently: write() reports an IoError ("Broken pipe", "File too
///    large") and the ordinary error path removes the temporaries and prints
///    the message. (Ignored dispositions are inherited by programs the
///    process would exec; wardtone execs none.)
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
  /// Seekable only when opened with OutputAccess::seekable; tell() works on
  /// either, seek() on a sequential output throws std::logic_error.
  bool seekable() const override { return access_ == OutputAccess::seekable; }
  std::uint64_t tell() const override { return file_offset_ + buffer_.size(); }
  void seek(std::uint64_t offset) override;
  void commit();
  /// Writes out the buffered bytes and closes the temporary, which then
  /// waits for commit() (or destruction) without holding a descriptor: for
  /// many outputs that appear together, a sequence's frames. Nothing more
  /// may be written. Outputs written directly or spooled keep their
  /// descriptor until commit().
  void finish();

 private:
  /// How the bytes reach the destination.
  enum class Route {
    rename_into_place,  ///< a temporary beside the destination, renamed by commit()
    direct,             ///< written straight to the destination (standard output, a device, a FIFO)
    spooled,            ///< an unlinked temporary, copied to the destination by commit()
  };

  void open_special(unsigned mode);
  void open_spool();
  void flush_buffer();
  void copy_spool_to_destination();
  void rename_into_place();

  std::string path_;
  std::string target_path_;  ///< for Route::rename_into_place: path_, or the file a symbolic link names
  std::string temporary_path_;
  int descriptor_ = -1;     ///< where write() puts the bytes
  int destination_ = -1;    ///< for Route::spooled: the descriptor commit() copies to
  bool owns_destination_ = false;  ///< destination_ (or descriptor_ for Route::direct) is ours to close
  OutputAccess access_ = OutputAccess::sequential;
  Route route_ = Route::rename_into_place;
  int temporary_slot_ = -1;  ///< where the interrupt handler finds the temporary
  std::uint64_t file_offset_ = 0;
  bool committed_ = false;
  std::string buffer_;
};

}  // namespace wardtone
