// SPDX-License-Identifier: MIT
#pragma once

#include <CLI/CLI.hpp>

#include <optional>
#include <string>
#include <vector>

namespace wardtone::app {

// The known option closest to a mistyped one ("--ldmx" → "--ldmax"), or
// none when nothing is close: a Damerau-Levenshtein distance of at most a
// third of the word (at least 1, at most 3), or the only option that starts
// with it. "--name=value" is compared by its name.
std::optional<std::string> closest_option(const std::string& unknown, const std::vector<std::string>& known);

// After a parse with allow_extras: an unknown option is a usage error that
// names the closest of `cli`'s options, and `help` ("wardtone --help") is
// the command that lists them.
void refuse_unknown_options(const CLI::App& cli, const std::string& help);

}  // namespace wardtone::app
