// SPDX-License-Identifier: MIT
#include "io/unlinked_temporary.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>

#include "wardtone/core/errors.hpp"

namespace wardtone::io {

int unlinked_temporary(const std::string& subject, const std::string& for_what) {
  const char* directory = std::getenv("TMPDIR");
  std::string pattern = std::string(directory && *directory ? directory : "/tmp") + "/wardtone-XXXXXX";
  const int descriptor = ::mkostemp(pattern.data(), O_CLOEXEC);
  if (descriptor < 0)
    throw IoError(subject, "cannot create a temporary file " + for_what + ": " + std::strerror(errno));
  ::unlink(pattern.c_str());
  return descriptor;
}

}  // namespace wardtone::io
