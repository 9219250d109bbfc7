// SPDX-License-Identifier: MIT
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace wardtone::app {

// The known option closest to a mistyped one ("--ldmx" → "--ldmax"), or
// none when nothing is close: a Damerau-Levenshtein distance of at most a
// third of the word (at least 1, at most 3), or the only option that starts
// with it. "--name=value" is compared by its name.
std::optional<std::string> closest_option(const std::string& unknown, const std::vector<std::string>& known);

}  // namespace wardtone::app
