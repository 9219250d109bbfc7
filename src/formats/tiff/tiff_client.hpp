// SPDX-License-Identifier: MIT
// libtiff over InputFile / ByteSink, with its messages captured per handle.
// Internal to the TIFF sources; not public API.
#pragma once

#include <tiffio.h>

#include <cstdarg>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "wardtone/io/byte_sink.hpp"
#include "wardtone/io/input_file.hpp"

namespace wardtone::tiff::detail {

// libtiff's allocations are capped at this each (TIFFOpenOptions): a strip
// count or a raw strip size from a hostile header cannot reach the heap.
inline constexpr std::int64_t max_single_allocation = std::int64_t{1} << 30;

// What one handle's callbacks and libtiff's handlers left behind. Heap-held,
// so that its address (libtiff's thandle_t and handler user data) is stable.
struct ClientState {
  InputFile* input = nullptr;
  ByteSink* output = nullptr;    // seekable
  std::uint64_t output_end = 0;  // the output's size: libtiff asks for SEEK_END
  bool discard = false;          // an abandoned writer: libtiff's flush must not write

  std::string name;              // as given to libtiff, so that messages can drop it
  std::exception_ptr exception;  // from InputFile / ByteSink, to rethrow as it is
  std::string error;             // libtiff's first error message since the last clear
  std::vector<std::string> warnings;

  void record_error(const char* module, const char* format, va_list arguments);
  void record_warning(const char* module, const char* format, va_list arguments);
  void clear_error() {
    error.clear();
    exception = nullptr;
  }
};

// An open libtiff handle. Every libtiff call on it must run while a Scope
// for it is alive on the calling thread: that routes the messages libtiff
// sends to its global handlers (those not tied to a handle) here too.
class Handle {
 public:
  // Throws the callbacks' exception, or CorruptInput naming the input with
  // libtiff's message, when libtiff cannot open the file.
  static Handle open_input(InputFile& input);
  // `big`: BigTIFF. `output` must be seekable (the writer checks). Throws
  // IoError naming it (or the sink's own exception).
  static Handle open_output(ByteSink& output, bool big);

  Handle(Handle&& other) noexcept;
  Handle& operator=(Handle&& other) = delete;
  Handle(const Handle&) = delete;
  ~Handle();

  TIFF* get() const { return tiff_; }
  ClientState& state() const { return *state_; }

  // For writers: flushes and closes, throwing when libtiff or the output
  // failed. Without it the destructor closes without writing anything more.
  void close_output();

  // After a libtiff call failed: rethrows the callbacks' exception, else
  // throws CorruptInput (inputs) or IoError (outputs) naming the file, with
  // `what` and libtiff's message on one line.
  [[noreturn]] void fail(const std::string& what) const;

  // Sets which state receives messages from libtiff's global handlers while
  // it lives (nests).
  class Scope {
   public:
    explicit Scope(const Handle& handle) : Scope(*handle.state_) {}
    explicit Scope(ClientState& state);
    Scope(const Scope&) = delete;
    Scope& operator=(const Scope&) = delete;
    ~Scope();

   private:
    ClientState* previous_;
  };

 private:
  Handle(TIFF* tiff, std::unique_ptr<ClientState> state) : tiff_(tiff), state_(std::move(state)) {}

  TIFF* tiff_ = nullptr;
  std::unique_ptr<ClientState> state_;
};

// Printable, one line, at most about `limit` bytes: for tag text and
// libtiff's messages in errors.
std::string one_line(const std::string& text, std::size_t limit = 200);

}  // namespace wardtone::tiff::detail
