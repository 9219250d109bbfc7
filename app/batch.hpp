// SPDX-License-Identifier: MIT
#pragma once

#include "command_line.hpp"

namespace wardtone::app {

// Converts every file of the batch, several at once; a bad file is reported
// with its name and the others still convert. Returns the exit status:
// 0 when all converted, 1 when any failed.
int run_batch(const Batch& batch);

}  // namespace wardtone::app
