// SPDX-License-Identifier: MIT
#pragma once

// Other programs the tests check outputs with (avifdec, djxl): found on
// PATH, run through the shell, their output collected.

#include <filesystem>
#include <optional>
#include <string>

namespace wardtone::testing {

// The program's path on PATH, or nullopt (the test then skips).
std::optional<std::filesystem::path> find_tool(const std::string& name);

struct ToolResult {
  int exit_code = -1;
  std::string output;  // standard output and standard error together
};

// Runs `command_line` with /bin/sh.
ToolResult run_tool(const std::string& command_line);

// `path` quoted for the shell.
std::string shell_quoted(const std::filesystem::path& path);

}  // namespace wardtone::testing
