// SPDX-License-Identifier: MIT
#include "convert/output_check.hpp"

#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <optional>

#include "wardtone/core/errors.hpp"

namespace wardtone::detail {
namespace {

// Where a name leads: the file itself when it exists (links and other names
// of it included), else the path it would be created at.
struct Destination {
  std::optional<std::pair<dev_t, ino_t>> file;
  std::filesystem::path resolved;
  bool folder = false;
};

Destination destination_of(const std::string& path) {
  Destination destination;
  struct stat status {};
  const int result = path == "-" ? ::fstat(STDOUT_FILENO, &status) : ::stat(path.c_str(), &status);
  if (result == 0) {
    destination.file = std::pair{status.st_dev, status.st_ino};
    destination.folder = S_ISDIR(status.st_mode);
  }
  if (path != "-") {
    std::error_code ignored;
    destination.resolved = std::filesystem::weakly_canonical(std::filesystem::absolute(path, ignored), ignored);
  }
  return destination;
}

std::optional<std::pair<dev_t, ino_t>> input_file(const std::string& path) {
  struct stat status {};
  const int result = path == "-" ? ::fstat(STDIN_FILENO, &status) : ::stat(path.c_str(), &status);
  // Only regular files can be overwritten by accident; a pipe or a terminal
  // shared by both streams is no conflict.
  if (result != 0 || !S_ISREG(status.st_mode)) return std::nullopt;
  return std::pair{status.st_dev, status.st_ino};
}

bool same(const Destination& a, const Destination& b) {
  if (a.file && b.file) return *a.file == *b.file;
  return !a.resolved.empty() && a.resolved == b.resolved;
}

}  // namespace

void check_outputs(const std::vector<NamedOutput>& outputs, const std::vector<std::string>& inputs) {
  std::vector<Destination> destinations;
  const NamedOutput* standard_output = nullptr;
  for (const NamedOutput& output : outputs) {
    if (output.path == "-") {
      if (standard_output)
        throw UsageError("-", fmt::format("{} and {} both name standard output; it can take one of them",
                                          standard_output->option, output.option));
      standard_output = &output;
    }
    destinations.push_back(destination_of(output.path));
    if (destinations.back().folder)
      throw UsageError(output.path, fmt::format("is a folder; {} names a file", output.option));
  }
  for (const std::string& input : inputs) {
    const auto file = input_file(input);
    const Destination named = input == "-" ? Destination{} : destination_of(input);
    for (std::size_t i = 0; i < outputs.size(); ++i) {
      // Standard output onto the input: refused whenever it is a regular
      // file (`1<>in.hdr`), which only a descriptor can make it.
      if ((file && destinations[i].file == file) || (outputs[i].path != "-" && same(destinations[i], named))) {
        if (outputs[i].path == "-")
          throw UsageError("-", fmt::format("standard output is the input picture {}; choose another output", input));
        throw UsageError(outputs[i].path, "is the input picture; choose another output");
      }
    }
  }
  for (std::size_t i = 0; i < outputs.size(); ++i)
    for (std::size_t j = i + 1; j < outputs.size(); ++j)
      if (outputs[i].path != "-" && outputs[j].path != "-" && same(destinations[i], destinations[j]))
        throw UsageError(outputs[j].path,
                         fmt::format("{} and {} both name this file; give each output its own", outputs[i].option,
                                     outputs[j].option));
}

}  // namespace wardtone::detail
