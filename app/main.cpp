// SPDX-License-Identifier: MIT
// The command line: parse, convert, print.
#include <tbb/global_control.h>

#include <exception>
#include <memory>
#include <new>
#include <string_view>

#include "batch.hpp"
#include "command_line.hpp"
#include "info_command.hpp"
#include "messages.hpp"
#include "wardtone/convert.hpp"
#include "wardtone/core/errors.hpp"
#include "wardtone/io/output_file.hpp"
#include "wardtone/viewer.hpp"

int main(int argc, char** argv) {
  using namespace wardtone;
  remove_temporaries_on_interrupt();
  // A subcommand first; a picture named "info" is ./info.
  if (argc >= 2 && std::string_view(argv[1]) == "info") return app::run_info(argc - 1, argv + 1);
  auto parsed = app::parse_command_line(argc, argv);
  std::unique_ptr<tbb::global_control> thread_limit;
  if (parsed.picture_threads > 0)
    thread_limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                         static_cast<std::size_t>(parsed.picture_threads));
  if (parsed.batch) return app::run_batch(*parsed.batch);
  if (parsed.sequence) return app::run_sequence(*parsed.sequence);
  if (!parsed.job) return parsed.exit_code;
  const ConvertRequest& job = *parsed.job;
  try {
    parsed.view ? view(job) : convert(job);
    return 0;
  } catch (const UsageError& error) {
    app::print_error(error.subject(), error.message());
    return 2;
  } catch (const Error& error) {
    app::print_error(error.subject().empty() ? job.input : error.subject(), error.message());
  } catch (const std::bad_alloc&) {
    app::print_error(job.input, "out of memory");
  } catch (const std::exception& error) {
    app::print_error(job.input, std::string("internal error: ") + error.what());
  }
  return 1;
}
