// SPDX-License-Identifier: MIT
#include "wardtone/io/input_file.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <memory>
#include <utility>
#include <vector>

#include "io/unlinked_temporary.hpp"
#include "wardtone/core/errors.hpp"

namespace wardtone {
namespace {

constexpr std::size_t buffer_size = InputFile::buffer_bytes;

std::string system_message() { return std::strerror(errno); }

// How long the wait is, for a message: "10 s", "0.25 s".
std::string seconds_text(std::chrono::milliseconds wait) {
  const auto ms = wait.count();
  std::string text = std::to_string(ms / 1000);
  if (ms % 1000 != 0) {
    std::string fraction = std::to_string(1000 + ms % 1000).substr(1);
    while (fraction.back() == '0') fraction.pop_back();
    text += "." + fraction;
  }
  return text + " s";
}

std::string bytes_text(std::uint64_t bytes) {
  std::string text = std::to_string(bytes) + " bytes";
  if (bytes >= (std::uint64_t{1} << 30)) {
    char approximate[32];
    std::snprintf(approximate, sizeof approximate, " (%.1f GiB)", static_cast<double>(bytes) / (1 << 30));
    text += approximate;
  }
  return text;
}

void make_blocking(int descriptor, const std::string& name) {
  const int flags = ::fcntl(descriptor, F_GETFL);
  if (flags < 0 || ::fcntl(descriptor, F_SETFL, flags & ~O_NONBLOCK) < 0)
    throw IoError(name, "cannot read: " + system_message());
}

// How spooling starts on a stream that was opened without blocking.
enum class Start {
  at_once,          // standard input: already open, read as it comes
  after_a_writer,   // a FIFO (O_NONBLOCK): wait, within the bound, for a process to open it for writing
  after_some_data,  // a character device (blocking again): wait, within the bound, for something to read
};

// Closes a descriptor unless it is released.
struct DescriptorGuard {
  int descriptor;
  ~DescriptorGuard() {
    if (descriptor >= 0) ::close(descriptor);
  }
  int release() { return std::exchange(descriptor, -1); }
};

// Standard input, FIFOs and devices cannot be read twice, so they are copied
// to a temporary file that is unlinked at once: it vanishes with the
// process, whatever happens. At most `limit` bytes are copied.
int spool(int source, const std::string& name, std::uint64_t limit, Start start, std::chrono::milliseconds wait,
          const StreamStartCheck& check_start) {
  DescriptorGuard spooled{io::unlinked_temporary(name, "to hold the input")};

  const auto deadline = std::chrono::steady_clock::now() + wait;
  if (start == Start::after_some_data) {
    pollfd readable{source, POLLIN, 0};
    int ready;
    do {
      const auto left = std::chrono::ceil<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
      ready = ::poll(&readable, 1, static_cast<int>(std::max<std::int64_t>(0, left.count())));
    } while (ready < 0 && errno == EINTR);
    if (ready < 0) throw IoError(name, "cannot read: " + system_message());
    if (ready == 0) throw IoError(name, "the device gave nothing to read in " + seconds_text(wait));
  }
  bool writer_seen = false;  // for Start::after_a_writer: a writer has opened the FIFO (and maybe closed it)
  std::uint64_t total = 0;
  std::unique_ptr<char[]> chunk(new char[buffer_size]);
  std::vector<unsigned char> first_bytes;  // for check_start, until it has seen them
  bool started = !check_start;
  for (;;) {
    ssize_t got = ::read(source, chunk.get(), buffer_size);
    if (got < 0) {
      if (errno == EINTR) continue;
      if (errno == EAGAIN && start == Start::after_a_writer) {
        // Nothing to read but no end of file: a writer holds the FIFO open.
        // From here on reading waits for it, however slow it is.
        make_blocking(source, name);
        start = Start::at_once;
        continue;
      }
      throw IoError(name, "read failed: " + system_message());
    }
    if (got == 0) {
      if (start != Start::after_a_writer || writer_seen) {  // the end of the input
        if (!started) check_start(first_bytes);
        break;
      }
      // A FIFO that no process has opened for writing reads as empty.
      // poll() wakes on data, and reports POLLHUP once a writer has come and
      // gone; a writer that is there without writing yet shows as EAGAIN on
      // the next read, hence the short slices.
      const auto left = std::chrono::ceil<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0)
        throw IoError(name, "no process is writing to the FIFO (waited " + seconds_text(wait) + ")");
      pollfd readable{source, POLLIN, 0};
      const int ready = ::poll(&readable, 1, static_cast<int>(std::min<std::int64_t>(50, left.count())));
      if (ready < 0 && errno != EINTR) throw IoError(name, "cannot read: " + system_message());
      if (ready > 0 && (readable.revents & (POLLHUP | POLLERR)) != 0) writer_seen = true;
      continue;
    }
    if (start == Start::after_a_writer) {
      make_blocking(source, name);
      start = Start::at_once;
    }
    if (static_cast<std::uint64_t>(got) > limit - total)
      throw LimitExceeded(name, "goes on past " + bytes_text(limit) +
                                    ", the most that is copied to a temporary file from a stream"
                                    " (standard input, a FIFO or a device)");
    total += static_cast<std::uint64_t>(got);
    if (!started) {
      const auto taken = std::min(static_cast<std::size_t>(got), stream_check_bytes - first_bytes.size());
      first_bytes.insert(first_bytes.end(), chunk.get(), chunk.get() + taken);
      if (first_bytes.size() == stream_check_bytes) {
        check_start(first_bytes);
        started = true;
      }
    }
    for (ssize_t done = 0; done < got;) {
      ssize_t put = ::write(spooled.descriptor, chunk.get() + done, static_cast<std::size_t>(got - done));
      if (put < 0) {
        if (errno == EINTR) continue;
        throw IoError(name, "cannot spool the input to a temporary file: " + system_message());
      }
      done += put;
    }
  }
  return spooled.release();
}

}  // namespace

InputFile InputFile::open(const std::string& path, std::uint64_t spool_limit, std::chrono::milliseconds writer_wait,
                          const StreamStartCheck& check_start) {
  InputFile file;
  file.name_ = path;
  struct stat status {};
  if (path == "-") {
    // Checked first: with descriptor 0 closed, the spool's own temporary
    // would become descriptor 0 and read as an empty picture.
    if (::fstat(STDIN_FILENO, &status) != 0) {
      if (errno == EBADF) throw IoError(path, "standard input is closed");
      throw IoError(path, "cannot inspect: " + system_message());
    }
    if (S_ISDIR(status.st_mode)) throw IoError(path, "standard input is a directory, not a picture");
    // A regular file is finite: the limit is for streams that may not end.
    const std::uint64_t limit = S_ISREG(status.st_mode) ? std::numeric_limits<std::uint64_t>::max() : spool_limit;
    file.descriptor_ = spool(STDIN_FILENO, path, limit, Start::at_once, writer_wait, check_start);
  } else {
    // O_NONBLOCK: opening a FIFO for reading would wait for a writer, and a
    // device (a serial line) for its carrier; the wait is bounded below.
    file.descriptor_ = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
    if (file.descriptor_ < 0) {
      const int error = errno;
      if (error == ENXIO && ::stat(path.c_str(), &status) == 0 && S_ISSOCK(status.st_mode))
        throw IoError(path, "is a socket, not a picture");
      errno = error;
      throw IoError(path, "cannot open for reading: " + system_message());
    }
  }
  if (::fstat(file.descriptor_, &status) != 0) throw IoError(path, "cannot inspect: " + system_message());
  if (S_ISDIR(status.st_mode)) throw IoError(path, "is a directory, not a picture");
  if (path != "-" && (S_ISFIFO(status.st_mode) || S_ISCHR(status.st_mode))) {
    Start start = Start::after_a_writer;
    if (S_ISCHR(status.st_mode)) {
      make_blocking(file.descriptor_, path);
      start = Start::after_some_data;
    }
    int spooled = spool(file.descriptor_, path, spool_limit, start, writer_wait, check_start);
    ::close(file.descriptor_);
    file.descriptor_ = spooled;
    if (::fstat(file.descriptor_, &status) != 0) throw IoError(path, "cannot inspect: " + system_message());
  } else if (!S_ISREG(status.st_mode)) {
    throw IoError(path, "is not a regular file");
  } else {
    make_blocking(file.descriptor_, path);
  }
  file.size_ = static_cast<std::uint64_t>(status.st_size);
  if (path != "-" && S_ISREG(status.st_mode)) {
    file.device_ = status.st_dev;
    file.inode_ = status.st_ino;
  }
  file.storage_.reset(new unsigned char[buffer_size]);
  file.buffer_ = file.storage_.get();
  return file;
}

InputFile InputFile::from_memory(std::string name, const void* bytes, std::size_t size) {
  InputFile file;
  file.name_ = std::move(name);
  file.memory_ = static_cast<const unsigned char*>(bytes);
  file.size_ = size;
  file.buffer_ = file.memory_;
  file.filled_ = size;
  return file;
}

InputFile InputFile::duplicate() const {
  if (memory_ != nullptr) return from_memory(name_, memory_, static_cast<std::size_t>(size_));
  InputFile file;
  file.name_ = name_;
  file.descriptor_ = ::fcntl(descriptor_, F_DUPFD_CLOEXEC, 0);
  if (file.descriptor_ < 0) throw IoError(name_, "cannot open it again: " + system_message());
  file.size_ = size_;
  file.device_ = device_;
  file.inode_ = inode_;
  file.storage_.reset(new unsigned char[buffer_size]);
  file.buffer_ = file.storage_.get();
  return file;
}

InputFile::InputFile(InputFile&& other) noexcept { *this = std::move(other); }

InputFile& InputFile::operator=(InputFile&& other) noexcept {
  if (this != &other) {
    if (descriptor_ >= 0) ::close(descriptor_);
    name_ = std::move(other.name_);
    descriptor_ = std::exchange(other.descriptor_, -1);
    size_ = other.size_;
    device_ = other.device_;
    inode_ = other.inode_;
    memory_ = other.memory_;
    storage_ = std::move(other.storage_);
    buffer_ = other.buffer_;
    buffer_start_ = other.buffer_start_;
    filled_ = other.filled_;
    cursor_ = other.cursor_;
  }
  return *this;
}

InputFile::~InputFile() {
  if (descriptor_ >= 0) ::close(descriptor_);
}

void InputFile::seek(std::uint64_t offset) {
  offset = std::min(offset, size_);
  if (memory_ != nullptr) {
    cursor_ = static_cast<std::size_t>(offset);
    return;
  }
  if (offset >= buffer_start_ && offset <= buffer_start_ + filled_) {
    cursor_ = static_cast<std::size_t>(offset - buffer_start_);
    return;
  }
  buffer_start_ = offset;
  filled_ = 0;
  cursor_ = 0;
}

void InputFile::refill() {
  if (memory_ != nullptr) return;
  buffer_start_ += cursor_;
  filled_ = 0;
  cursor_ = 0;
  if (buffer_start_ < size_) filled_ = read_at(storage_.get(), buffer_size, buffer_start_);
}

// Some bytes (at least one) at `offset`, which lies before the file's size
// as it was opened: a file that has become shorter is an error, not an end.
std::size_t InputFile::read_at(unsigned char* destination, std::size_t count, std::uint64_t offset) const {
  for (;;) {
    const ssize_t got = ::pread(descriptor_, destination, count, static_cast<off_t>(offset));
    if (got > 0) return static_cast<std::size_t>(got);
    if (got == 0) throw IoError(name_, "the file became shorter while it was read");
    if (errno != EINTR) throw IoError(name_, "read failed: " + system_message());
  }
}

std::size_t InputFile::read_range(void* destination, std::size_t count, std::uint64_t offset) const {
  if (offset >= size_) return 0;
  count = static_cast<std::size_t>(std::min<std::uint64_t>(count, size_ - offset));
  auto* out = static_cast<unsigned char*>(destination);
  if (memory_ != nullptr) {
    std::memcpy(out, memory_ + offset, count);
    return count;
  }
  std::size_t done = 0;
  while (done < count) done += read_at(out + done, count - done, offset + done);
  return done;
}

// A read of a buffer or more goes straight to the destination: copying it
// through the buffer cost a second pass over every byte of a band.
std::size_t InputFile::read_past_buffer(unsigned char* destination, std::size_t count) {
  buffer_start_ += cursor_;
  filled_ = 0;
  cursor_ = 0;
  std::size_t done = 0;
  while (done < count && buffer_start_ < size_) {
    const std::size_t want = static_cast<std::size_t>(std::min<std::uint64_t>(count - done, size_ - buffer_start_));
    const std::size_t got = read_at(destination + done, want, buffer_start_);
    done += got;
    buffer_start_ += got;
  }
  return done;
}

std::span<const unsigned char> InputFile::peek(std::size_t count) {
  if (memory_ == nullptr && filled_ - cursor_ < count && filled_ - cursor_ < buffer_size) {
    // Move the unread bytes to the front and fill the rest of the buffer.
    const std::size_t kept = filled_ - cursor_;
    std::memmove(storage_.get(), storage_.get() + cursor_, kept);
    buffer_start_ += cursor_;
    cursor_ = 0;
    filled_ = kept;
    while (filled_ < std::min(count, buffer_size) && buffer_start_ + filled_ < size_)
      filled_ += read_at(storage_.get() + filled_, buffer_size - filled_, buffer_start_ + filled_);
  }
  return {buffer_ + cursor_, std::min(count, filled_ - cursor_)};
}

int InputFile::refill_and_get() {
  refill();
  if (cursor_ < filled_) return buffer_[cursor_++];
  return -1;
}

std::size_t InputFile::read(void* destination, std::size_t count) {
  auto* out = static_cast<unsigned char*>(destination);
  std::size_t done = 0;
  while (done < count) {
    if (cursor_ == filled_ && memory_ == nullptr && count - done >= buffer_size) {
      done += read_past_buffer(out + done, count - done);
      break;
    }
    if (cursor_ == filled_) {
      refill();
      if (cursor_ == filled_) break;
    }
    std::size_t take = std::min(count - done, filled_ - cursor_);
    std::memcpy(out + done, buffer_ + cursor_, take);
    cursor_ += take;
    done += take;
  }
  return done;
}

}  // namespace wardtone
