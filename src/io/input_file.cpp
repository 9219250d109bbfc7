// SPDX-License-Identifier: MIT
#include "wardtone/io/input_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <utility>

#include "wardtone/core/errors.hpp"

namespace wardtone {
namespace {

constexpr std::size_t buffer_size = 1 << 18;

std::string system_message() { return std::strerror(errno); }

// Standard input and pipes cannot be read twice, so they are copied to a
// temporary file that is unlinked at once: it vanishes with the process,
// whatever happens.
int spool(int source, const std::string& name) {
  const char* directory = std::getenv("TMPDIR");
  std::string pattern = std::string(directory && *directory ? directory : "/tmp") + "/wardtone-stdin-XXXXXX";
  int descriptor = ::mkstemp(pattern.data());
  if (descriptor < 0) throw IoError(name, "cannot create a temporary file to hold the input: " + system_message());
  ::unlink(pattern.c_str());
  std::unique_ptr<char[]> chunk(new char[buffer_size]);
  for (;;) {
    ssize_t got = ::read(source, chunk.get(), buffer_size);
    if (got == 0) break;
    if (got < 0) {
      if (errno == EINTR) continue;
      ::close(descriptor);
      throw IoError(name, "read failed: " + system_message());
    }
    for (ssize_t done = 0; done < got;) {
      ssize_t put = ::write(descriptor, chunk.get() + done, static_cast<std::size_t>(got - done));
      if (put < 0) {
        if (errno == EINTR) continue;
        ::close(descriptor);
        throw IoError(name, "cannot spool the input to a temporary file: " + system_message());
      }
      done += put;
    }
  }
  return descriptor;
}

}  // namespace

InputFile InputFile::open(const std::string& path) {
  InputFile file;
  file.name_ = path;
  if (path == "-") {
    file.descriptor_ = spool(STDIN_FILENO, path);
  } else {
    file.descriptor_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (file.descriptor_ < 0) throw IoError(path, "cannot open for reading: " + system_message());
  }
  struct stat status {};
  if (::fstat(file.descriptor_, &status) != 0) throw IoError(path, "cannot inspect: " + system_message());
  if (S_ISDIR(status.st_mode)) throw IoError(path, "is a directory, not a picture");
  if (S_ISFIFO(status.st_mode) || S_ISCHR(status.st_mode) || S_ISSOCK(status.st_mode)) {
    int spooled = spool(file.descriptor_, path);
    ::close(file.descriptor_);
    file.descriptor_ = spooled;
    if (::fstat(file.descriptor_, &status) != 0) throw IoError(path, "cannot inspect: " + system_message());
  } else if (!S_ISREG(status.st_mode)) {
    throw IoError(path, "is not a regular file");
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
  while (filled_ == 0 && buffer_start_ < size_) {
    ssize_t got = ::pread(descriptor_, storage_.get(), buffer_size, static_cast<off_t>(buffer_start_));
    if (got < 0) {
      if (errno == EINTR) continue;
      throw IoError(name_, "read failed: " + system_message());
    }
    if (got == 0) {
      throw IoError(name_, "the file became shorter while it was read");
    }
    filled_ = static_cast<std::size_t>(got);
  }
}

std::span<const unsigned char> InputFile::peek(std::size_t count) {
  if (memory_ == nullptr && filled_ - cursor_ < count && filled_ - cursor_ < buffer_size) {
    // Move the unread bytes to the front and fill the rest of the buffer.
    const std::size_t kept = filled_ - cursor_;
    std::memmove(storage_.get(), storage_.get() + cursor_, kept);
    buffer_start_ += cursor_;
    cursor_ = 0;
    filled_ = kept;
    while (filled_ < std::min(count, buffer_size) && buffer_start_ + filled_ < size_) {
      ssize_t got = ::pread(descriptor_, storage_.get() + filled_, buffer_size - filled_,
                            static_cast<off_t>(buffer_start_ + filled_));
      if (got < 0) {
        if (errno == EINTR) continue;
        throw IoError(name_, "read failed: " + system_message());
      }
      if (got == 0) throw IoError(name_, "the file became shorter while it was read");
      filled_ += static_cast<std::size_t>(got);
    }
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
