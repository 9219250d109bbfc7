// SPDX-License-Identifier: MIT
#pragma once

#include <optional>
#include <stdexcept>
#include <string>

#include "wardtone/formats/registry.hpp"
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
  int png_compression_level = 2;
  ReaderOptions reader;
};

struct ParsedCommandLine {
  std::optional<Job> job;  // empty when the program should exit now
  int exit_code = 0;       // for that case: 0 after --help or --version, 2 after a usage error
};

ParsedCommandLine parse_command_line(int argc, char** argv);

}  // namespace wardtone::app
