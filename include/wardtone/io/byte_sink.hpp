// SPDX-License-Identifier: MIT
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>

namespace wardtone {

/// Where an encoder's bytes go: a file (OutputFile), memory (MemorySink, for
/// pictures embedded in the HTML page) or standard output (OutputFile "-"),
/// so that one encoder serves them all.
///
/// Writers whose libraries seek back (libtiff's directory offset, OpenEXR's
/// offset table) need a seekable sink: seekable() true, tell() the position
/// the next write() goes to, seek() moving it (within or past what was
/// written, as in a file). They refuse a sink that is not seekable. The
/// defaults are those of a sequential sink: tell() and seek() throw
/// std::logic_error naming the sink.
class ByteSink {
 public:
  virtual ~ByteSink() = default;
  virtual const std::string& name() const = 0;  ///< the subject of error messages
  virtual void write(const void* bytes, std::size_t count) = 0;

  virtual bool seekable() const { return false; }
  virtual std::uint64_t tell() const { throw std::logic_error(name() + ": this output cannot tell its position"); }
  virtual void seek(std::uint64_t /*offset*/) { throw std::logic_error(name() + ": this output cannot seek"); }
};

/// Bytes in a string, seekable: a write goes to the current position,
/// overwriting what is there and growing the string past its end (a seek
/// past the end, then a write, fills the gap with zero bytes as a file
/// would). Its name is "(memory)" unless the constructor is given one.
class MemorySink final : public ByteSink {
 public:
  MemorySink() = default;
  explicit MemorySink(std::string name) : name_(std::move(name)) {}

  const std::string& name() const override { return name_; }
  void write(const void* bytes, std::size_t count) override {
    const char* data = static_cast<const char*>(bytes);
    if (position_ == bytes_.size()) {
      bytes_.append(data, count);
    } else {
      const auto at = static_cast<std::size_t>(position_);
      if (at > bytes_.size()) bytes_.resize(at, '\0');
      const std::size_t overwritten = std::min(count, bytes_.size() - at);
      bytes_.replace(at, overwritten, data, count);
    }
    position_ += count;
  }
  bool seekable() const override { return true; }
  std::uint64_t tell() const override { return position_; }
  void seek(std::uint64_t offset) override { position_ = offset; }

  /// What was written. Whoever changes its size through bytes() seeks next.
  std::string& bytes() { return bytes_; }
  const std::string& bytes() const { return bytes_; }

 private:
  std::string name_ = "(memory)";
  std::string bytes_;
  std::uint64_t position_ = 0;
};

}  // namespace wardtone
