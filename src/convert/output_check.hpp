// SPDX-License-Identifier: MIT
#pragma once

#include <string>
#include <vector>

namespace wardtone::detail {

// An output of a run and the option that named it, for the messages.
struct NamedOutput {
  std::string option;  // "-o", "--html", ...
  std::string path;    // "-" for standard output
};

// Refuses, with UsageError, a set of outputs in which two name the same file
// (compared by device and inode where the files exist, else by their
// resolved paths), one names an input, standard output is named twice or is
// an input (a descriptor opened onto it), or one is an existing folder. All
// before any work, so that a run never overwrites its own input or output.
void check_outputs(const std::vector<NamedOutput>& outputs, const std::vector<std::string>& inputs);

}  // namespace wardtone::detail
