// SPDX-License-Identifier: MIT
#include "support/command.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace wardtone::testing {
namespace {

std::string shell_quote(const std::string& text) {
  std::string quoted(1, '\'');
  for (char c : text) {
    if (c == '\'') quoted.append("'\\''");
    else quoted.push_back(c);
  }
  quoted.push_back('\'');
  return quoted;
}

}  // namespace

std::string read_file(const std::filesystem::path& path) {
  std::ifstream stream(path, std::ios::binary);
  if (!stream) throw std::runtime_error("cannot read " + path.string());
  std::ostringstream bytes;
  bytes << stream.rdbuf();
  return bytes.str();
}

void write_file(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream stream(path, std::ios::binary);
  stream.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!stream) throw std::runtime_error("cannot write " + path.string());
}

TemporaryDirectory::TemporaryDirectory() {
  std::string pattern = (std::filesystem::temp_directory_path() / "wardtone-test-XXXXXX").string();
  if (::mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
  path_ = pattern;
}

TemporaryDirectory::~TemporaryDirectory() {
  std::error_code ignored;
  std::filesystem::remove_all(path_, ignored);
}

std::vector<std::string> TemporaryDirectory::entries() const {
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(path_)) names.push_back(entry.path().filename());
  std::sort(names.begin(), names.end());
  return names;
}

CommandResult run_wardtone(const std::vector<std::string>& arguments, const std::string& standard_input,
                           const std::string& prelude) {
  TemporaryDirectory streams;
  // Appends piece by piece: GCC 12 misreports operator+ chains (-Wrestrict).
  std::string command;
  if (!prelude.empty()) {
    // exec: the limits bind the program itself, not a shell waiting for it.
    // The group takes the redirections, so a failing prelude's message lands
    // in `err` like the program's would.
    command.append("{ ");
    command.append(prelude);
    command.append(" && exec ");
  }
  command.append(shell_quote(WARDTONE_EXECUTABLE));
  auto add = [&command](const char* separator, const std::string& word) {
    command.append(separator);
    command.append(shell_quote(word));
  };
  for (const auto& argument : arguments) add(" ", argument);
  if (!prelude.empty()) command.append("; }");
  add(" < ", standard_input.empty() ? std::string("/dev/null") : standard_input);
  add(" > ", (streams / "out").string());
  add(" 2> ", (streams / "err").string());
  int status = std::system(command.c_str());
  CommandResult result;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  result.out = read_file(streams / "out");
  result.err = read_file(streams / "err");
  return result;
}

}  // namespace wardtone::testing
