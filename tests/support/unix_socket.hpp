// SPDX-License-Identifier: MIT
// A socket bound at a path, for tests of outputs that name one.
#pragma once

#include <filesystem>

namespace wardtone::testing {

// A Unix stream socket bound at `path`, closed on destruction (the node
// stays, as a socket's does); bound() is false when that failed.
class BoundSocket {
 public:
  explicit BoundSocket(const std::filesystem::path& path);
  BoundSocket(const BoundSocket&) = delete;
  BoundSocket& operator=(const BoundSocket&) = delete;
  ~BoundSocket();
  bool bound() const { return bound_; }

 private:
  int descriptor_ = -1;
  bool bound_ = false;
};

}  // namespace wardtone::testing
