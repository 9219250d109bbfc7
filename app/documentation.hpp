// SPDX-License-Identifier: MIT
#pragma once

// The installed documentation (man page, shell completions), generated from
// the CLI11 option table that drives --help, so that the three cannot
// disagree: an option added to the table appears in all of them.

#include <CLI/CLI.hpp>

#include <string>
#include <string_view>

namespace wardtone::app {

// wardtone.1 in man(7) macros: NAME, SYNOPSIS, DESCRIPTION, OPTIONS (every
// option --help lists, in its order), EXAMPLES (the --help footer), EXIT
// STATUS.
// From the main command's option table and wardtone info's.
std::string man_page(const CLI::App& cli, const CLI::App& info);

inline constexpr const char* completion_shells = "bash, zsh, fish";
// The completion script for `shell` (bash, zsh or fish); throws
// std::invalid_argument for another.
std::string completion_script(const CLI::App& cli, const CLI::App& info, std::string_view shell);

}  // namespace wardtone::app
