// SPDX-License-Identifier: MIT
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace wardtone::testing {

struct CommandResult {
  int exit_code = -1;
  std::string out;  // standard output
  std::string err;  // standard error
};

// Runs the wardtone executable with `arguments`, standard input from
// `standard_input` when given, and collects what it printed. `prelude`, when
// given, is shell text run first in the shell that then becomes the program
// ("ulimit -v 98304 && export MALLOC_ARENA_MAX=2"), so that limits and
// environment reach the program alone; if it fails the program never runs.
CommandResult run_wardtone(const std::vector<std::string>& arguments, const std::string& standard_input = "",
                           const std::string& prelude = "");

// A fresh, empty directory under the system's temporary folder, removed on destruction.
class TemporaryDirectory {
 public:
  TemporaryDirectory();
  TemporaryDirectory(const TemporaryDirectory&) = delete;
  TemporaryDirectory& operator=(const TemporaryDirectory&) = delete;
  ~TemporaryDirectory();
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }
  std::vector<std::string> entries() const;  // file names, sorted

 private:
  std::filesystem::path path_;
};

std::string read_file(const std::filesystem::path& path);
void write_file(const std::filesystem::path& path, const std::string& bytes);

}  // namespace wardtone::testing
