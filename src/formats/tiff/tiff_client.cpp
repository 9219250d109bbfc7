// SPDX-License-Identifier: MIT
#include "formats/tiff/tiff_client.hpp"

#include <algorithm>
#include <cstdio>
#include <limits>
#include <mutex>
#include <new>
#include <utility>

#include "wardtone/core/errors.hpp"

namespace wardtone::tiff::detail {
namespace {

// TIFFOpenOptions and per-handle handlers arrived in libtiff 4.5.0.
#if defined(TIFFLIB_VERSION) && TIFFLIB_VERSION >= 20221213
#define WARDTONE_TIFF_OPEN_OPTIONS 1
#else
#define WARDTONE_TIFF_OPEN_OPTIONS 0
#endif

// Enough for every message libtiff composes; longer ones are cut.
constexpr std::size_t message_bytes = 1024;
constexpr std::size_t max_warnings = 20;

// The handle whose libtiff call runs on this thread, for the global handlers.
thread_local ClientState* active_state = nullptr;

std::string format_message(const std::string& name, const char* module, const char* format, va_list arguments) {
  char buffer[message_bytes];
  // The format is libtiff's own (its handlers' contract), never user text.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wformat-nonliteral"
  int written = std::vsnprintf(buffer, sizeof buffer, format != nullptr ? format : "", arguments);
#pragma GCC diagnostic pop
  std::string text = written < 0 ? std::string("(unprintable message)") : std::string(buffer);
  // libtiff names the file as the module or as a "name: " prefix; the
  // exception's subject names it already.
  if (!name.empty() && text.compare(0, name.size() + 2, name + ": ") == 0) text.erase(0, name.size() + 2);
  std::string where = module != nullptr ? module : "";
  if (!where.empty() && where != name) text = where + ": " + text;
  return one_line(text);
}

// --- libtiff's handlers: C callbacks, so nothing may throw out of them ---

void record_error_nothrow(ClientState& state, const char* module, const char* format, va_list arguments) {
  try {
    state.record_error(module, format, arguments);
  } catch (...) {
    if (!state.exception) state.exception = std::current_exception();
  }
}

void record_warning_nothrow(ClientState& state, const char* module, const char* format, va_list arguments) {
  try {
    state.record_warning(module, format, arguments);
  } catch (...) {
    // A lost warning is no reason to fail the picture.
  }
}

#if WARDTONE_TIFF_OPEN_OPTIONS
int handle_error(TIFF*, void* user_data, const char* module, const char* format, va_list arguments) {
  record_error_nothrow(*static_cast<ClientState*>(user_data), module, format, arguments);
  return 1;  // handled: libtiff's global handlers (which print) are skipped
}

int handle_warning(TIFF*, void* user_data, const char* module, const char* format, va_list arguments) {
  record_warning_nothrow(*static_cast<ClientState*>(user_data), module, format, arguments);
  return 1;
}
#endif

// Global handlers for messages that reach no per-handle handler (libtiff
// before 4.5, and the calls in 4.5 that still use TIFFErrorExt): routed to
// the handle active on this thread, else to whatever was installed before,
// so that other users of libtiff in the process see no change.
TIFFErrorHandler previous_error = nullptr;
TIFFErrorHandler previous_warning = nullptr;
TIFFErrorHandlerExt previous_error_ext = nullptr;
TIFFErrorHandlerExt previous_warning_ext = nullptr;

void global_error(const char* module, const char* format, va_list arguments) {
  if (active_state != nullptr) {
    record_error_nothrow(*active_state, module, format, arguments);
  } else if (previous_error != nullptr) {
    previous_error(module, format, arguments);
  }
}

void global_warning(const char* module, const char* format, va_list arguments) {
  if (active_state != nullptr) {
    record_warning_nothrow(*active_state, module, format, arguments);
  } else if (previous_warning != nullptr) {
    previous_warning(module, format, arguments);
  }
}

// libtiff calls both kinds of global handler for one message; the plain
// one above records it.
void global_error_ext(thandle_t handle, const char* module, const char* format, va_list arguments) {
  if (active_state == nullptr && previous_error_ext != nullptr) previous_error_ext(handle, module, format, arguments);
}

void global_warning_ext(thandle_t handle, const char* module, const char* format, va_list arguments) {
  if (active_state == nullptr && previous_warning_ext != nullptr)
    previous_warning_ext(handle, module, format, arguments);
}

void install_global_handlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    previous_error = TIFFSetErrorHandler(global_error);
    previous_warning = TIFFSetWarningHandler(global_warning);
    previous_error_ext = TIFFSetErrorHandlerExt(global_error_ext);
    previous_warning_ext = TIFFSetWarningHandlerExt(global_warning_ext);
  });
}

ClientState& state_of(thandle_t handle) { return *static_cast<ClientState*>(handle); }

// The offset a seek asks for, or nullopt-like false when it is before 0.
// libtiff passes negative SEEK_CUR / SEEK_END offsets as wrapped toff_t.
bool seek_target(std::uint64_t current, std::uint64_t end, toff_t offset, int whence, std::uint64_t& target) {
  if (whence == SEEK_SET) {
    target = offset;
    return true;
  }
  const std::uint64_t base = whence == SEEK_CUR ? current : end;
  const auto delta = static_cast<std::int64_t>(offset);
  if (delta < 0) {
    const auto back = static_cast<std::uint64_t>(-(delta + 1)) + 1;
    if (back > base) return false;
    target = base - back;
  } else {
    target = base + static_cast<std::uint64_t>(delta);
  }
  return true;
}

constexpr auto seek_failed = static_cast<toff_t>(-1);

// --- InputFile callbacks ---

tmsize_t read_input(thandle_t handle, void* buffer, tmsize_t size) {
  ClientState& state = state_of(handle);
  if (size < 0) return -1;
  try {
    return static_cast<tmsize_t>(state.input->read(buffer, static_cast<std::size_t>(size)));
  } catch (...) {
    state.exception = std::current_exception();
    return -1;
  }
}

tmsize_t write_input(thandle_t, void*, tmsize_t) { return -1; }

toff_t seek_input(thandle_t handle, toff_t offset, int whence) {
  ClientState& state = state_of(handle);
  std::uint64_t target = 0;
  if (!seek_target(state.input->position(), state.input->size(), offset, whence, target)) return seek_failed;
  // InputFile stops at the end; the position returned then differs from the
  // one asked for, which libtiff takes as a failed seek (a truncated file).
  state.input->seek(target);
  return state.input->position();
}

toff_t size_input(thandle_t handle) { return state_of(handle).input->size(); }

// --- ByteSink callbacks ---

tmsize_t read_output(thandle_t, void*, tmsize_t) { return -1; }

tmsize_t write_output(thandle_t handle, void* buffer, tmsize_t size) {
  ClientState& state = state_of(handle);
  if (state.discard || size < 0) return -1;
  try {
    state.output->write(buffer, static_cast<std::size_t>(size));
    state.output_end = std::max(state.output_end, state.output->tell());
    return size;
  } catch (...) {
    state.exception = std::current_exception();
    return -1;
  }
}

toff_t seek_output(thandle_t handle, toff_t offset, int whence) {
  ClientState& state = state_of(handle);
  std::uint64_t target = 0;
  if (!seek_target(state.output->tell(), state.output_end, offset, whence, target)) return seek_failed;
  if (target > static_cast<std::uint64_t>(std::numeric_limits<off_t>::max())) return seek_failed;
  try {
    // libtiff seeks to the end before every strip; OutputFile::seek would
    // flush its buffer each time, so a seek to where it stands is skipped.
    if (target != state.output->tell()) state.output->seek(target);
    return target;
  } catch (...) {
    state.exception = std::current_exception();
    return seek_failed;
  }
}

toff_t size_output(thandle_t handle) { return state_of(handle).output_end; }

int close_client(thandle_t) { return 0; }

// No mapping: InputFile does its own buffering, and memory inputs are
// served by read() without a copy worth avoiding.
int map_client(thandle_t, void**, toff_t*) { return 0; }
void unmap_client(thandle_t, void*, toff_t) {}

TIFF* open_client(ClientState& state, const char* mode, TIFFReadWriteProc read, TIFFReadWriteProc write,
                  TIFFSeekProc seek, TIFFSizeProc size) {
#if WARDTONE_TIFF_OPEN_OPTIONS
  TIFFOpenOptions* options = TIFFOpenOptionsAlloc();
  if (options == nullptr) throw std::bad_alloc();
  TIFFOpenOptionsSetMaxSingleMemAlloc(options, static_cast<tmsize_t>(max_single_allocation));
  TIFFOpenOptionsSetErrorHandlerExtR(options, handle_error, &state);
  TIFFOpenOptionsSetWarningHandlerExtR(options, handle_warning, &state);
  TIFF* tiff = TIFFClientOpenExt(state.name.c_str(), mode, &state, read, write, seek, close_client, size, map_client,
                                 unmap_client, options);
  TIFFOpenOptionsFree(options);
  return tiff;
#else
  return TIFFClientOpen(state.name.c_str(), mode, &state, read, write, seek, close_client, size, map_client,
                        unmap_client);
#endif
}

}  // namespace

void ClientState::record_error(const char* module, const char* format, va_list arguments) {
  // The first error is the specific one; libtiff follows it with generic
  // ones ("Cannot read ...") as the failure travels up.
  if (!error.empty()) return;
  error = format_message(name, module, format, arguments);
}

void ClientState::record_warning(const char* module, const char* format, va_list arguments) {
  if (warnings.size() >= max_warnings) return;
  std::string text = format_message(name, module, format, arguments);
  if (std::find(warnings.begin(), warnings.end(), text) == warnings.end()) warnings.push_back(std::move(text));
}

Handle::Scope::Scope(ClientState& state) : previous_(std::exchange(active_state, &state)) {}
Handle::Scope::~Scope() { active_state = previous_; }

Handle Handle::open_input(InputFile& input) {
  install_global_handlers();
  auto state = std::make_unique<ClientState>();
  state->input = &input;
  state->name = input.name();
  Scope scope(*state);
  // "m": no memory mapping (map_client declines anyway).
  TIFF* tiff = open_client(*state, "rm", read_input, write_input, seek_input, size_input);
  Handle handle(tiff, std::move(state));
  if (tiff == nullptr) handle.fail("not a readable TIFF file");
  return handle;
}

Handle Handle::open_output(ByteSink& output, bool big) {
  install_global_handlers();
  auto state = std::make_unique<ClientState>();
  state->output = &output;
  state->name = output.name();
  state->output_end = output.tell();
  Scope scope(*state);
  TIFF* tiff = open_client(*state, big ? "w8" : "w", read_output, write_output, seek_output, size_output);
  Handle handle(tiff, std::move(state));
  if (tiff == nullptr) handle.fail("cannot start the TIFF file");
  return handle;
}

Handle::Handle(Handle&& other) noexcept : tiff_(std::exchange(other.tiff_, nullptr)), state_(std::move(other.state_)) {}

Handle::~Handle() {
  if (tiff_ == nullptr) return;
  Scope scope(*state_);
  // TIFFClose flushes a writer; an unfinished one must not write a
  // directory for a picture that is not all there.
  if (state_->output != nullptr) state_->discard = true;
  TIFFClose(tiff_);
}

void Handle::close_output() {
  Scope scope(*state_);
  state_->clear_error();
  const bool flushed = TIFFFlush(tiff_) != 0;
  TIFF* tiff = std::exchange(tiff_, nullptr);
  TIFFClose(tiff);
  if (!flushed || state_->exception || !state_->error.empty()) fail("cannot complete the TIFF file");
}

void Handle::fail(const std::string& what) const {
  if (state_->exception) std::rethrow_exception(state_->exception);
  std::string message = what;
  if (!state_->error.empty()) message += ": " + state_->error;
  if (state_->input != nullptr) throw CorruptInput(state_->input->name(), message);
  throw IoError(state_->output->name(), message);
}

std::string one_line(const std::string& text, std::size_t limit) {
  std::string out;
  out.reserve(std::min(text.size(), limit + 3));
  for (char c : text) {
    auto byte = static_cast<unsigned char>(c);
    if (byte == 0) break;
    const char printable = byte < 0x20 || byte == 0x7f ? ' ' : c;
    if (printable == ' ' && (out.empty() || out.back() == ' ')) continue;
    if (out.size() >= limit) {
      out += "...";
      return out;
    }
    out += printable;
  }
  while (!out.empty() && out.back() == ' ') out.pop_back();
  return out;
}

}  // namespace wardtone::tiff::detail
