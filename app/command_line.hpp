// SPDX-License-Identifier: MIT
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "sequence.hpp"
#include "wardtone/convert.hpp"

namespace wardtone::app {

// Many inputs in one call (-O DIR): every option applies to every file.
struct Batch {
  std::vector<ConvertRequest> jobs;        // one per input, outputs named after the inputs
  std::optional<std::string> report_path;  // one JSON array for the whole batch
  bool quiet = false;                      // no warnings, progress or summary
  int threads = 0;                         // --jobs: threads for the batch; 0: one per core
};

struct ParsedCommandLine {
  std::optional<ConvertRequest> job;  // a single conversion (-o)
  std::optional<Batch> batch;         // or a batch (-O)
  bool quiet = false;
  int exit_code = 0;  // when neither is set: 0 after --help or --version, 2 after a usage error
  int picture_threads = 0;  // --threads: the most threads the program uses; 0: one per core
  std::optional<SequenceJob> sequence = std::nullopt;  // --sequence, or wardtone stats|plan|apply
  bool view = false;  // `wardtone view`: the job makes the viewer page alone (wardtone::view)
};

ParsedCommandLine parse_command_line(int argc, char** argv);

}  // namespace wardtone::app
