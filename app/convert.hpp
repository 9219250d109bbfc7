// SPDX-License-Identifier: MIT
#pragma once

#include <string>

#include "command_line.hpp"

namespace wardtone::app {

// Runs one conversion and returns its report as JSON text (also written to
// job.report_path when set); throws wardtone::Error or UsageError.
std::string convert(const Job& job);

}  // namespace wardtone::app
