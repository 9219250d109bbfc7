// SPDX-License-Identifier: MIT
#pragma once

#include <string_view>

namespace wardtone::detail {

// A file of src/viewer/web by its name ("viewer.js"), compiled into the
// library at build time; empty for a name that is not there.
std::string_view viewer_asset(std::string_view name);

}  // namespace wardtone::detail
