// SPDX-License-Identifier: MIT
#include "support/shared_data.hpp"

#include <cstdlib>
#include <system_error>

namespace wardtone::testing {

std::optional<std::filesystem::path> shared_data_dir() {
  const char* from_environment = std::getenv("WARDTONE_SHARED_DATA");
  std::filesystem::path folder = from_environment && *from_environment ? from_environment : WARDTONE_SHARED_DATA;
  std::error_code error;
  if (!std::filesystem::is_directory(folder, error)) return std::nullopt;
  return folder;
}

}  // namespace wardtone::testing
