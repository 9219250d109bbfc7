// SPDX-License-Identifier: MIT
#pragma once

#include <filesystem>
#include <optional>

namespace wardtone::testing {

// The shared test pictures: $WARDTONE_SHARED_DATA if set, else the folder
// the build was configured with; nullopt when that folder does not exist,
// so that tests needing it can GTEST_SKIP().
std::optional<std::filesystem::path> shared_data_dir();

}  // namespace wardtone::testing
