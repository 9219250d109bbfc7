// SPDX-License-Identifier: MIT
#include "support/unix_socket.hpp"

#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstring>

namespace wardtone::testing {

BoundSocket::BoundSocket(const std::filesystem::path& path) {
  descriptor_ = ::socket(AF_UNIX, SOCK_STREAM, 0);
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  if (descriptor_ < 0 || path.string().size() >= sizeof address.sun_path) return;
  std::strcpy(address.sun_path, path.c_str());
  bound_ = ::bind(descriptor_, reinterpret_cast<sockaddr*>(&address), sizeof address) == 0;
}

BoundSocket::~BoundSocket() {
  if (descriptor_ >= 0) ::close(descriptor_);
}

}  // namespace wardtone::testing
