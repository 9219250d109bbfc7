// SPDX-License-Identifier: MIT
#include "batch_inputs.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <set>
#include <system_error>

#include "wardtone/core/errors.hpp"
#include "wardtone/formats/format_table.hpp"

namespace wardtone::app {
namespace {

// The extensions of the formats this build reads: what a folder's pictures
// are told by (their content decides the format once opened).
std::set<std::string> picture_extensions() {
  std::set<std::string> extensions;
  for (const FormatRow* row : format_table())
    if (row->reads())
      for (std::string_view alias : row->aliases) extensions.emplace(alias);
  return extensions;
}

std::string lower(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(), [](unsigned char c) { return std::tolower(c); });
  return text;
}

}  // namespace

std::vector<BatchInput> batch_inputs(const std::vector<std::string>& inputs, bool recursive) {
  namespace fs = std::filesystem;
  std::vector<BatchInput> list;
  const std::set<std::string> extensions = picture_extensions();
  for (const std::string& input : inputs) {
    std::error_code error;
    if (input == "-" || !fs::is_directory(input, error)) {
      list.push_back({input, fs::path(input).stem()});
      continue;
    }
    if (!recursive) throw UsageError(input, "is a folder; -r converts the pictures in it and its subfolders");
    std::vector<fs::path> found;
    for (fs::recursive_directory_iterator it(input, fs::directory_options::follow_directory_symlink, error), end;
         !error && it != end; it.increment(error)) {
      if (!it->is_regular_file(error)) continue;
      const std::string extension = lower(it->path().extension().string());
      if (extension.size() > 1 && extensions.count(extension.substr(1)) > 0) found.push_back(it->path());
    }
    if (error) throw UsageError(input, fmt::format("cannot list the folder: {}", error.message()));
    if (found.empty())
      throw UsageError(input, "holds no picture (no file with a readable format's extension, such as .hdr or .exr)");
    std::sort(found.begin(), found.end());
    for (const fs::path& file : found)
      list.push_back({file.string(), file.lexically_relative(input).replace_extension()});
  }
  return list;
}

}  // namespace wardtone::app
