// SPDX-License-Identifier: MIT
#pragma once

#include <cstddef>
#include <string>

#include "wardtone/io/byte_sink.hpp"

namespace wardtone::testing {

// A sink with only ByteSink's defaults for seeking: what a pipe or a socket
// would be to a writer.
class AppendOnlySink final : public ByteSink {
 public:
  const std::string& name() const override { return name_; }
  void write(const void* bytes, std::size_t count) override { bytes_.append(static_cast<const char*>(bytes), count); }
  const std::string& bytes() const { return bytes_; }

 private:
  std::string name_ = "append-only sink";
  std::string bytes_;
};

}  // namespace wardtone::testing
