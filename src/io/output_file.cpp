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
constexpr std::size_t direct_write_bytes = 1 << 14;

std::string system_message() { return std::strerror(errno); }

// The signals after which the temporaries are removed and the process ends.
constexpr int interrupt_signals[] = {SIGINT, SIGTERM, SIGHUP};

// Temporaries a signal handler may have to remove. The handler can only do
// async-signal-safe work, so the paths live in fixed slots of atomic
// pointers rather than in a container that could be mid-update.
// A sequence's frames wait for their renames together, so the slots are
// many; the search starts after the slot taken last, so that taking one
// stays cheap while most are free.
constexpr std::size_t temporary_slots = std::size_t{1} << 16;
std::atomic<char*> temporaries[temporary_slots];
std::atomic<std::size_t> next_free_slot{0};

int remember_temporary(const std::string& path) {
  char* copy = ::strdup(path.c_str());
  const std::size_t first = next_free_slot.load();
  for (std::size_t i = 0; i < temporary_slots; ++i) {
    const std::size_t slot = (first + i) % temporary_slots;
    char* expected = nullptr;
    if (temporaries[slot].load() == nullptr && temporaries[slot].compare_exchange_strong(expected, copy)) {
      next_free_slot.store((slot + 1) % temporary_slots);
      return static_cast<int>(slot);
    }
  }
  std::free(copy);
  return -1;  // more outputs open at once than slots: that one is not cleaned on a signal
}

void forget_temporary(int slot) {
  if (slot < 0) return;
  std::free(temporaries[static_cast<std::size_t>(slot)].exchange(nullptr));
}

// Temporaries created but not yet in a slot. The creating thread blocks the
// interrupts, but a process-directed signal then goes to another thread
// (oneTBB's workers), whose handler must wait for the slot to be filled.
std::atomic<int> temporaries_being_created{0};

extern "C" void remove_temporaries_and_die(int signal_number) {
  while (temporaries_being_created.load() > 0) {
  }
  for (auto& slot : temporaries) {
    char* path = slot.load();
    if (path != nullptr) ::unlink(path);
  }
  ::signal(signal_number, SIG_DFL);
  ::raise(signal_number);  // delivered when the handler returns, with the default action: the process ends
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

// The folder part of `path` with its trailing slash ("" for a bare name).
std::string folder_of(const std::string& path) {
  const std::size_t slash = path.rfind('/');
  return slash == std::string::npos ? std::string() : path.substr(0, slash + 1);
}

}  // namespace

void remove_temporaries_on_interrupt() {
  struct sigaction action {};
  action.sa_handler = remove_temporaries_and_die;
  sigemptyset(&action.sa_mask);
  for (int signal_number : interrupt_signals) sigaddset(&action.sa_mask, signal_number);
  for (int signal_number : interrupt_signals) {
    // One that the parent ignores (nohup, a background job's SIGINT) stays ignored.
    struct sigaction inherited {};
    if (::sigaction(signal_number, nullptr, &inherited) == 0 && inherited.sa_handler == SIG_IGN) continue;
    ::sigaction(signal_number, &action, nullptr);
  }
  // SIGPIPE (a reader of standard output or of a FIFO went away) and SIGXFSZ
  // (`ulimit -f`) would end the process without a word and, for SIGXFSZ,
  // leave the temporary that grew too large. A handler could remove the
  // temporaries, but ignoring them is better: write() then fails with EPIPE
  // or EFBIG, the writer throws an IoError, destructors remove the
  // temporaries as after any other failure, and the message says why.
  struct sigaction ignore {};
  ignore.sa_handler = SIG_IGN;
  sigemptyset(&ignore.sa_mask);
  ::sigaction(SIGPIPE, &ignore, nullptr);
  ::sigaction(SIGXFSZ, &ignore, nullptr);
}

OutputFile::OutputFile(std::string path, OutputAccess access) : path_(std::move(path)), access_(access) {
  if (path_ == "-") {
    destination_ = STDOUT_FILENO;
    if (access_ == OutputAccess::sequential) {
      route_ = Route::direct;
      descriptor_ = STDOUT_FILENO;
    } else {
      route_ = Route::spooled;
      open_spool();
    }
    return;
  }
  // Anything but a regular file is written as it is, never replaced: as
  // root, renaming a temporary onto /dev/null would replace the device.
  // (stat follows a symbolic link: a link to a device writes the device.)
  struct stat existing {};
  if (::stat(path_.c_str(), &existing) == 0 && !S_ISREG(existing.st_mode)) {
    open_special(existing.st_mode);
    return;
  }
  // A symbolic link is written through, as a shell's `>` would: the file it
  // names is replaced and the link kept. Renaming onto the link itself would
  // turn it into a regular file; as root, `-o /dev/stdout` with standard
  // output on a file would have replaced /dev/stdout. (A dangling link is
  // replaced by the new file.)
  target_path_ = path_;
  struct stat link {};
  if (::lstat(path_.c_str(), &link) == 0 && S_ISLNK(link.st_mode)) {
    if (char* resolved = ::realpath(path_.c_str(), nullptr)) {
      target_path_ = resolved;
      std::free(resolved);
    }
  }
  // The temporary sits in the destination's folder so that rename() is
  // atomic. Its name is NAME.wardtone-XXXXXX, which tells whose it is; when
  // that is too long for the file system (NAME within 16 bytes of NAME_MAX,
  // or the whole path near PATH_MAX), a fixed short name in the same folder.
  std::string pattern = target_path_ + ".wardtone-XXXXXX";
  // An interrupt between creating the temporary and registering it would
  // leave it behind: hold the interrupts until it is registered.
  sigset_t interrupts, previous;
  sigemptyset(&interrupts);
  for (int signal_number : interrupt_signals) sigaddset(&interrupts, signal_number);
  ::pthread_sigmask(SIG_BLOCK, &interrupts, &previous);
  ++temporaries_being_created;
  descriptor_ = ::mkostemp(pattern.data(), O_CLOEXEC);
  if (descriptor_ < 0 && errno == ENAMETOOLONG) {
    pattern = folder_of(target_path_) + ".wardtone-XXXXXX";
    descriptor_ = ::mkostemp(pattern.data(), O_CLOEXEC);
  }
  const int creation_error = errno;
  if (descriptor_ >= 0) {
    temporary_path_ = pattern;
    temporary_slot_ = remember_temporary(temporary_path_);
  }
  --temporaries_being_created;
  ::pthread_sigmask(SIG_SETMASK, &previous, nullptr);
  errno = creation_error;
  if (descriptor_ < 0) throw IoError(path_, "cannot create the output: " + system_message());
  // mkstemp makes the file 0600; pictures are normally shared like other
  // files. (commit() gives it an existing destination's mode instead.)
  mode_t mask = ::umask(0);
  ::umask(mask);
  ::fchmod(descriptor_, 0666 & ~mask);
}

void OutputFile::open_special(unsigned mode) {
  if (S_ISDIR(mode)) throw IoError(path_, "is a directory; name a file to write");
  if (S_ISSOCK(mode)) throw IoError(path_, "is a socket; wardtone cannot write a picture to a socket");
  if (S_ISBLK(mode)) throw IoError(path_, "is a block device; wardtone does not write pictures onto block devices");
  if (!S_ISCHR(mode) && !S_ISFIFO(mode)) throw IoError(path_, "is not a file, a device or a FIFO that can be written");
  // O_NONBLOCK: opening a FIFO that no process reads would wait forever
  // (it fails with ENXIO instead), and a device such as a serial line would
  // wait for its carrier. The descriptor is made blocking again at once.
  // No O_CREAT: if the special file vanished meanwhile, no regular file
  // takes its place.
  const int opened = ::open(path_.c_str(), O_WRONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
  if (opened < 0) {
    if (errno == ENXIO && S_ISFIFO(mode)) throw IoError(path_, "no process is reading the FIFO");
    throw IoError(path_, "cannot open for writing: " + system_message());
  }
  const int flags = ::fcntl(opened, F_GETFL);
  if (flags < 0 || ::fcntl(opened, F_SETFL, flags & ~O_NONBLOCK) < 0) {
    const int error = errno;
    ::close(opened);
    errno = error;
    throw IoError(path_, "cannot open for writing: " + system_message());
  }
  destination_ = opened;
  owns_destination_ = true;
  if (access_ == OutputAccess::sequential) {
    route_ = Route::direct;
    descriptor_ = opened;
    return;
  }
  // A writer that seeks back cannot do so on a FIFO or a terminal, and a
  // device that accepts lseek (/dev/null) is no file either: the picture is
  // made whole in a temporary and copied out on commit().
  route_ = Route::spooled;
  try {
    open_spool();
  } catch (...) {
    ::close(opened);
    throw;
  }
}

void OutputFile::open_spool() {
  const char* directory = std::getenv("TMPDIR");
  std::string pattern = std::string(directory && *directory ? directory : "/tmp") + "/wardtone-stdout-XXXXXX";
  descriptor_ = ::mkostemp(pattern.data(), O_CLOEXEC);
  if (descriptor_ < 0) throw IoError(path_, "cannot create a temporary file to spool the output: " + system_message());
  // Unlinked at once: it vanishes with the process, whatever happens.
  ::unlink(pattern.c_str());
}

OutputFile::~OutputFile() {
  if (descriptor_ >= 0 && descriptor_ != destination_) ::close(descriptor_);
  if (destination_ >= 0 && owns_destination_) ::close(destination_);
  if (route_ == Route::rename_into_place && !committed_) ::unlink(temporary_path_.c_str());
  forget_temporary(std::exchange(temporary_slot_, -1));
}

void OutputFile::write(const void* bytes, std::size_t count) {
  // A large piece (a PNG strip's chunk) goes out as it is: copying it in
  // cost a pass over it, and a buffer grown to hold such pieces took fresh
  // pages that fault one by one (a sixth of a 1 Mpx run's page faults).
  if (count >= direct_write_bytes) {
    if (!buffer_.empty()) flush_buffer();
    write_all(descriptor_, static_cast<const char*>(bytes), count, path_);
    file_offset_ += count;
    return;
  }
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

void OutputFile::copy_spool_to_destination() {
  if (::lseek(descriptor_, 0, SEEK_SET) < 0) throw IoError(path_, "cannot rewind the spooled output: " + system_message());
  std::string chunk(flush_threshold, '\0');
  for (;;) {
    ssize_t got = ::read(descriptor_, chunk.data(), chunk.size());
    if (got < 0 && errno == EINTR) continue;
    if (got < 0) throw IoError(path_, "cannot read the spooled output: " + system_message());
    if (got == 0) break;
    write_all(destination_, chunk.data(), static_cast<std::size_t>(got), path_);
  }
  ::close(std::exchange(descriptor_, -1));
}

void OutputFile::finish() {
  if (route_ != Route::rename_into_place || descriptor_ < 0) return;
  flush_buffer();
  // Replacing an existing file keeps its permission bits (not the
  // temporary's 0600 or umask-derived mode). rename() replaces the name, not
  // the file: other hard links to the old file still show the old content.
  struct stat existing {};
  if (::stat(target_path_.c_str(), &existing) == 0 && S_ISREG(existing.st_mode))
    ::fchmod(descriptor_, existing.st_mode & 0777);  // best effort: the picture matters more than its mode
  if (::close(std::exchange(descriptor_, -1)) != 0) throw IoError(path_, "write failed: " + system_message());
  std::string().swap(buffer_);  // a waiting output holds no memory either
}

void OutputFile::commit() {
  if (route_ == Route::rename_into_place) {
    finish();
    return rename_into_place();
  }
  flush_buffer();
  if (route_ == Route::spooled) copy_spool_to_destination();
  committed_ = true;
  descriptor_ = -1;
  if (owns_destination_ && ::close(std::exchange(destination_, -1)) != 0)
    throw IoError(path_, "write failed: " + system_message());
  destination_ = -1;
}

void OutputFile::rename_into_place() {
  if (::rename(temporary_path_.c_str(), target_path_.c_str()) != 0)
    throw IoError(path_, "cannot move the finished output into place: " + system_message());
  forget_temporary(std::exchange(temporary_slot_, -1));
  committed_ = true;
}

}  // namespace wardtone
