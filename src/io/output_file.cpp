// SPDX-License-Identifier: MIT
#include "wardtone/io/output_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <pthread.h>
#include <signal.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <utility>

#include "wardtone/core/errors.hpp"

namespace wardtone {
namespace {

constexpr std::size_t flush_threshold = 1 << 18;

std::string system_message() { return std::strerror(errno); }

// Temporaries a signal handler may have to remove. The handler can only do
// async-signal-safe work, so the paths live in fixed slots of atomic
// pointers rather than in a container that could be mid-update.
constexpr std::size_t temporary_slots = 512;
std::atomic<char*> temporaries[temporary_slots];

int remember_temporary(const std::string& path) {
  char* copy = ::strdup(path.c_str());
  for (std::size_t slot = 0; slot < temporary_slots; ++slot) {
    char* expected = nullptr;
    if (temporaries[slot].compare_exchange_strong(expected, copy)) return static_cast<int>(slot);
  }
  std::free(copy);
  return -1;  // more outputs open at once than slots: that one is not cleaned on a signal
}

void forget_temporary(int slot) {
  if (slot < 0) return;
  std::free(temporaries[static_cast<std::size_t>(slot)].exchange(nullptr));
}

extern "C" void remove_temporaries_and_die(int signal_number) {
  for (auto& slot : temporaries) {
    char* path = slot.load();
    if (path != nullptr) ::unlink(path);
  }
  ::signal(signal_number, SIG_DFL);
  ::raise(signal_number);
}

void write_all(int descriptor, const char* bytes, std::size_t count, const std::string& path) {
  while (count > 0) {
    ssize_t put = ::write(descriptor, bytes, count);
    if (put < 0) {
      if (errno == EINTR) continue;
      throw IoError(path, "write failed: " + system_message());
    }
    bytes += put;
    count -= static_cast<std::size_t>(put);
  }
}

}  // namespace

void remove_temporaries_on_interrupt() {
  struct sigaction action {};
  action.sa_handler = remove_temporaries_and_die;
  sigemptyset(&action.sa_mask);
  ::sigaction(SIGINT, &action, nullptr);
  ::sigaction(SIGTERM, &action, nullptr);
}

OutputFile::OutputFile(std::string path, OutputAccess access) : path_(std::move(path)), access_(access) {
  if (path_ == "-" && access_ == OutputAccess::sequential) {
    descriptor_ = STDOUT_FILENO;
    return;
  }
  if (path_ == "-") {
    const char* directory = std::getenv("TMPDIR");
    std::string pattern = std::string(directory && *directory ? directory : "/tmp") + "/wardtone-stdout-XXXXXX";
    descriptor_ = ::mkostemp(pattern.data(), O_CLOEXEC);
    if (descriptor_ < 0) throw IoError(path_, "cannot create a temporary file for standard output: " + system_message());
    ::unlink(pattern.c_str());
    spooled_ = true;
    return;
  }
  // The temporary sits beside the destination so that rename() is atomic.
  std::string pattern = path_ + ".wardtone-XXXXXX";
  // An interrupt between creating the temporary and registering it would
  // leave it behind: hold SIGINT and SIGTERM until it is registered.
  sigset_t interrupts, previous;
  sigemptyset(&interrupts);
  sigaddset(&interrupts, SIGINT);
  sigaddset(&interrupts, SIGTERM);
  ::pthread_sigmask(SIG_BLOCK, &interrupts, &previous);
  descriptor_ = ::mkostemp(pattern.data(), O_CLOEXEC);
  const int creation_error = errno;
  if (descriptor_ >= 0) {
    temporary_path_ = pattern;
    temporary_slot_ = remember_temporary(temporary_path_);
  }
  ::pthread_sigmask(SIG_SETMASK, &previous, nullptr);
  errno = creation_error;
  if (descriptor_ < 0) throw IoError(path_, "cannot create the output: " + system_message());
  // mkstemp makes the file 0600; pictures are normally shared like other files.
  mode_t mask = ::umask(0);
  ::umask(mask);
  ::fchmod(descriptor_, 0666 & ~mask);
}

OutputFile::~OutputFile() {
  if (committed_ || descriptor_ == STDOUT_FILENO) return;
  if (descriptor_ >= 0) ::close(descriptor_);
  if (!spooled_) ::unlink(temporary_path_.c_str());
  forget_temporary(temporary_slot_);
}

void OutputFile::write(const void* bytes, std::size_t count) {
  buffer_.append(static_cast<const char*>(bytes), count);
  if (buffer_.size() >= flush_threshold) flush_buffer();
}

void OutputFile::flush_buffer() {
  write_all(descriptor_, buffer_.data(), buffer_.size(), path_);
  file_offset_ += buffer_.size();
  buffer_.clear();
}

void OutputFile::seek(std::uint64_t offset) {
  if (access_ != OutputAccess::seekable) throw std::logic_error("OutputFile::seek on a sequential output");
  flush_buffer();
  if (::lseek(descriptor_, static_cast<off_t>(offset), SEEK_SET) < 0)
    throw IoError(path_, "cannot seek in the output: " + system_message());
  file_offset_ = offset;
}

void OutputFile::copy_spool_to_standard_output() {
  if (::lseek(descriptor_, 0, SEEK_SET) < 0) throw IoError(path_, "cannot rewind the spooled output: " + system_message());
  std::string chunk(flush_threshold, '\0');
  for (;;) {
    ssize_t got = ::read(descriptor_, chunk.data(), chunk.size());
    if (got < 0 && errno == EINTR) continue;
    if (got < 0) throw IoError(path_, "cannot read the spooled output: " + system_message());
    if (got == 0) break;
    write_all(STDOUT_FILENO, chunk.data(), static_cast<std::size_t>(got), path_);
  }
  ::close(std::exchange(descriptor_, -1));
}

void OutputFile::commit() {
  flush_buffer();
  if (spooled_) {
    copy_spool_to_standard_output();
    committed_ = true;
    return;
  }
  if (path_ == "-") {
    committed_ = true;
    return;
  }
  if (::close(std::exchange(descriptor_, -1)) != 0) throw IoError(path_, "write failed: " + system_message());
  if (::rename(temporary_path_.c_str(), path_.c_str()) != 0)
    throw IoError(path_, "cannot move the finished output into place: " + system_message());
  forget_temporary(temporary_slot_);
  committed_ = true;
}

}  // namespace wardtone
