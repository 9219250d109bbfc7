// SPDX-License-Identifier: MIT
#include "info_command.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <memory>
#include <new>
#include <string>
#include <vector>

#include "help_format.hpp"
#include "messages.hpp"
#include "option_suggestion.hpp"
#include "reader_options.hpp"
#include "wardtone/core/errors.hpp"
#include "wardtone/describe.hpp"

namespace wardtone::app {

void add_info_options(CLI::App& cli, InfoArguments& arguments) {
  cli.name("wardtone info");
  cli.description(
      "wardtone info: what HDR pictures hold: format, size, units, exposure and colour correction, primaries, view, "
      "parts and channels, and the luminance statistics (over the pixels with data, as a conversion would count "
      "them)");
  cli.formatter(std::make_shared<HelpFormatter>());
  cli.add_option("FILE", arguments.inputs, "HDR pictures; - reads standard input")->required();
  cli.add_flag("--json", arguments.json, "one JSON object per picture (an array for several) instead of lines");
  add_reader_options(cli, arguments.options, arguments.reader_text);
}

int run_info(int argc, char** argv) {
  CLI::App cli;
  InfoArguments arguments;
  add_info_options(cli, arguments);
  cli.allow_extras();
  constexpr const char* help = "wardtone info --help";
  try {
    try {
      cli.parse(argc, argv);
    } catch (const CLI::ParseError&) {
      // A mistyped option may also leave FILE unmatched: the typo is the
      // mistake to name.
      refuse_unknown_options(cli, help);
      throw;
    }
    refuse_unknown_options(cli, help);
    apply_reader_options(arguments.reader_text, arguments.options);
  } catch (const CLI::Success& success) {
    return cli.exit(success);
  } catch (const CLI::ParseError& error) {
    print_error("", std::string(error.what()) + " (see " + help + ")");
    return 2;
  } catch (const UsageError& error) {
    print_error(error.subject(), error.message());
    return 2;
  }

  // Every file is described that can be; one that cannot is an error line
  // and the exit status, not the end of the list.
  std::vector<PictureDescription> described;
  int status = 0;
  for (const std::string& input : arguments.inputs) {
    try {
      described.push_back(describe(input, arguments.options));
      if (!arguments.json) std::fputs(description_text(described.back()).c_str(), stdout);
    } catch (const Error& error) {
      print_error(error.subject().empty() ? input : error.subject(), error.message());
      status = 1;
    } catch (const std::bad_alloc&) {
      print_error(input, "out of memory");
      status = 1;
    } catch (const std::exception& error) {
      print_error(input, std::string("internal error: ") + error.what());
      status = 1;
    }
  }
  if (arguments.json && !described.empty()) std::fputs(description_json(described).c_str(), stdout);
  if (std::fflush(stdout) != 0) {
    print_error("-", "cannot write to standard output");
    return 1;
  }
  return status;
}

}  // namespace wardtone::app
