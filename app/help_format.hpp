// SPDX-License-Identifier: MIT
#pragma once

#include <CLI/CLI.hpp>

#include <cstddef>
#include <string>

namespace wardtone::app {

// The width --help is laid out for: a terminal's default.
inline constexpr std::size_t help_columns = 80;

// Breaks `text` into lines of at most `width` characters (UTF-8 code points)
// at spaces; a word longer than the width gets a line of its own. Existing
// line breaks are kept.
std::string wrap_text(const std::string& text, std::size_t width);

// CLI11 2.1 prints each description on one line however long it is; this
// formatter wraps descriptions, the program's description and the footer so
// that --help fits help_columns.
class HelpFormatter final : public CLI::Formatter {
 public:
  HelpFormatter();
  std::string make_option_desc(const CLI::Option* option) const override;
  std::string make_description(const CLI::App* app) const override;
};

}  // namespace wardtone::app
