// SPDX-License-Identifier: MIT
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "wardtone/formats/registry.hpp"
#include "wardtone/pipeline/false_color.hpp"
#include "wardtone/pipeline/tone_map.hpp"

namespace wardtone::app {

// A request that cannot be right whatever the input holds: exit status 2.
class UsageError : public std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Job {
  std::string input;
  std::string output;
  std::optional<std::string> report_path;
  ToneMapSettings settings;
  OutputFormat output_format = OutputFormat::png;  // --format, else the output's extension
  int jpeg_quality = 92;
  int png_compression_level = 1;
  ReaderOptions reader;
  bool quiet = false;  // no warnings on standard error
  // Outputs beside the display image.
  std::optional<std::string> visibility_path;
  std::optional<std::string> falsecolor_path;
  FalseColorSettings falsecolor;
  std::optional<std::string> html_path;
};

// Many inputs in one call (-O DIR): every option applies to every file.
struct Batch {
  std::vector<Job> jobs;               // one per input, outputs named after the inputs
  std::optional<std::string> report_path;  // one JSON array for the whole batch
  bool quiet = false;                  // no warnings, progress or summary
  int threads = 0;                     // --jobs: threads for the batch; 0: one per core
};

struct ParsedCommandLine {
  std::optional<Job> job;      // a single conversion (-o)
  std::optional<Batch> batch;  // or a batch (-O)
  bool quiet = false;
  int exit_code = 0;  // when neither is set: 0 after --help or --version, 2 after a usage error
  int picture_threads = 0;  // --threads: the most threads the program uses; 0: one per core
};

ParsedCommandLine parse_command_line(int argc, char** argv);

}  // namespace wardtone::app
