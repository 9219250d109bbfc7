// SPDX-License-Identifier: MIT
#pragma once

#include <CLI/CLI.hpp>

#include <cstdint>
#include <string>

#include "wardtone/formats/format_table.hpp"

namespace wardtone::app {

// What the picture is and how it is reduced before anything reads it: the
// options that conversions and `wardtone info` share, defined once.
struct ReaderOptionText {
  std::string view, units, crop, resize;
  std::int64_t downsample = 1;
  std::int64_t memory_budget_mib = static_cast<std::int64_t>(default_memory_budget >> 20);
};

// --part and --max-pixels go straight into `options`; the rest is text
// until apply_reader_options.
void add_reader_options(CLI::App& cli, ReaderOptions& options, ReaderOptionText& text);
// Throws UsageError for text no option takes.
void apply_reader_options(const ReaderOptionText& text, ReaderOptions& options);

}  // namespace wardtone::app
