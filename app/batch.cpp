// SPDX-License-Identifier: MIT
#include "batch.hpp"

#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <mutex>
#include <string>
#include <vector>

#include "messages.hpp"
#include "wardtone/convert.hpp"
#include "wardtone/core/text.hpp"
#include "wardtone/core/errors.hpp"

namespace wardtone::app {
namespace {

// One line, redrawn in place, only when a person watches standard error.
class Progress {
 public:
  Progress(std::size_t total, bool enabled) : total_(total), enabled_(enabled) {}

  void update(std::size_t done, const std::string& current) {
    if (!enabled_) return;
    std::lock_guard lock(mutex_);
    double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    double rate = elapsed > 0.0 ? static_cast<double>(done) / elapsed : 0.0;
    double left = rate > 0.0 ? static_cast<double>(total_ - done) / rate : 0.0;
    std::string name = terminal_text(current.size() > 40 ? "..." + current.substr(current.size() - 37) : current);
    std::fprintf(stderr, "\r\033[K[%zu/%zu] %s  %.1f files/s  %.0f s left", done, total_, name.c_str(), rate, left);
    std::fflush(stderr);
  }

  // Messages must not land in the middle of the bar.
  void print(const std::string& line) {
    std::lock_guard lock(mutex_);
    if (enabled_) std::fputs("\r\033[K", stderr);
    std::fputs(line.c_str(), stderr);
  }

  void close() {
    if (!enabled_) return;
    std::fputs("\r\033[K", stderr);
  }

 private:
  std::size_t total_;
  bool enabled_;
  std::mutex mutex_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};


}  // namespace

int run_batch(const Batch& batch) {
  const std::size_t total = batch.jobs.size();
  Progress progress(total, !batch.quiet && ::isatty(STDERR_FILENO));
  std::vector<std::string> reports(total);
  std::vector<std::string> failures(total);
  std::atomic<std::size_t> done{0};

  // Whole files run in parallel, one task each so that both cores stay busy
  // when file sizes differ; the rows inside each file share the same
  // threads (oneTBB's work stealing), so --jobs bounds them all.
  auto convert_one = [&](std::size_t index) {
    const ConvertRequest& job = batch.jobs[index];
    progress.update(done.load(), job.input);
    try {
      // Isolated: while this file waits for its own rows, its thread must
      // not start another file (oneTBB's work stealing would), or --jobs
      // would no longer bound the files in flight.
      tbb::this_task_arena::isolate([&] { reports[index] = convert(job).report_json; });
    } catch (const UsageError& error) {
      failures[index] = error.what();
      progress.print(error_line(error.subject(), error.message()));
    } catch (const Error& error) {
      const std::string& subject = error.subject().empty() ? job.input : error.subject();
      failures[index] = error.message();
      progress.print(error_line(subject, error.message()));
    } catch (const std::exception& error) {
      failures[index] = error.what();
      progress.print(error_line(job.input, std::string("internal error: ") + error.what()));
    }
    progress.update(++done, job.input);
  };
  // Asking for more threads than --threads (or the machine) allows changes
  // nothing but makes oneTBB print a "TBB Warning" on stderr, past -q.
  const auto allowed =
      static_cast<int>(tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));
  tbb::task_arena arena(batch.threads > 0 ? std::min(batch.threads, allowed) : tbb::task_arena::automatic);
  arena.execute([&] {
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, total, 1),
        [&](const tbb::blocked_range<std::size_t>& range) {
          for (std::size_t index = range.begin(); index < range.end(); ++index) convert_one(index);
        },
        tbb::simple_partitioner());
  });
  progress.close();

  std::size_t failed = 0;
  for (const std::string& failure : failures) failed += failure.empty() ? 0 : 1;
  if (batch.report_path) {
    std::vector<BatchOutcome> outcomes;
    for (std::size_t i = 0; i < total; ++i)
      outcomes.push_back({batch.jobs[i].input, batch.jobs[i].output, reports[i], failures[i]});
    try {
      write_report(*batch.report_path, batch_report_json(outcomes));
    } catch (const Error& error) {
      print_error(error.subject(), error.message());
      return 1;
    }
  }
  if (!batch.quiet)
    std::fprintf(stderr, "wardtone: %zu of %zu converted, %zu failed\n", total - failed, total, failed);
  return failed == 0 ? 0 : 1;
}

}  // namespace wardtone::app
