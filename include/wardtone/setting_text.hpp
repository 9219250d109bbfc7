// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// A mapping's settings given as (name, text) pairs under the command line's
/// option names without the dashes ("ldmax", "adapt", "exclude-above", ...):
/// how front ends other than the command line (Python's keyword arguments)
/// take the same settings with the same checks and messages.

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "wardtone/pipeline/mapping.hpp"

namespace wardtone::option_text {

/// The names settings() takes, in the command line's order.
const std::vector<std::string_view>& setting_names();

/// The settings from `options`, each parsed as the command line parses its
/// option. Throws UsageError naming the option for a bad value, an unknown
/// name, or a pair the command line refuses (--scale with --calibrate,
/// --region with --fixation).
ToneMapSettings settings(const std::vector<std::pair<std::string, std::string>>& options);

}  // namespace wardtone::option_text
