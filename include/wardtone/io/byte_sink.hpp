// SPDX-License-Identifier: MIT
#pragma once

#include <cstddef>
#include <string>

namespace wardtone {

// Where an encoder's bytes go: a file (OutputFile) or memory (MemorySink,
// for pictures embedded in the HTML page), so that one encoder serves both.
class ByteSink {
 public:
  virtual ~ByteSink() = default;
  virtual const std::string& name() const = 0;  // the subject of error messages
  virtual void write(const void* bytes, std::size_t count) = 0;
};

class MemorySink final : public ByteSink {
 public:
  const std::string& name() const override { return name_; }
  void write(const void* bytes, std::size_t count) override {
    bytes_.append(static_cast<const char*>(bytes), count);
  }
  std::string& bytes() { return bytes_; }

 private:
  std::string name_ = "(memory)";
  std::string bytes_;
};

}  // namespace wardtone
