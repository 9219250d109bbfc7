// SPDX-License-Identifier: MIT
#pragma once

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

#include "reader_options.hpp"

namespace wardtone::app {

struct InfoArguments {
  std::vector<std::string> inputs;
  bool json = false;
  ReaderOptions options;
  ReaderOptionText reader_text;
};

// wardtone info's option table, the one its --help lists and the man
// page's section on it is written from.
void add_info_options(CLI::App& cli, InfoArguments& arguments);

// `wardtone info [options] FILE...`: what each picture holds (describe()),
// as lines or --json. argv[0] is "info". Returns the exit status.
int run_info(int argc, char** argv);

}  // namespace wardtone::app
