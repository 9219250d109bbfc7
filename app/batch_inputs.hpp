// SPDX-License-Identifier: MIT
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace wardtone::app {

// One input of a batch and where its output goes under -O DIR.
struct BatchInput {
  std::string path;
  std::filesystem::path name;  // the output's path under DIR, without extension
};

// The inputs as given, with every folder replaced by the pictures under it
// (with `recursive`, -r): the regular files whose extension a reading format
// answers to, in sorted order of their paths, each named by its path inside
// the folder (DIR/sub/a.png for FOLDER/sub/a.hdr). A file given by name is
// named by its stem, whatever its extension. Throws UsageError for a folder
// without `recursive`, and for a folder that holds no picture.
std::vector<BatchInput> batch_inputs(const std::vector<std::string>& inputs, bool recursive);

}  // namespace wardtone::app
