// SPDX-License-Identifier: MIT
#pragma once

#include "command_line.hpp"

namespace wardtone::app {

// Runs one conversion; throws wardtone::Error or UsageError.
void convert(const Job& job);

}  // namespace wardtone::app
