// SPDX-License-Identifier: MIT
#include "help_format.hpp"

#include <sstream>
#include <vector>

namespace wardtone::app {
namespace {

// Code points, not bytes: "cd/m²" takes five columns.
std::size_t columns(const std::string& text) {
  std::size_t count = 0;
  for (unsigned char c : text) count += (c & 0xc0) != 0x80 ? 1 : 0;
  return count;
}

// Where the option descriptions start, as CLI11 counts it.
constexpr std::size_t description_column = 30;

}  // namespace

std::string wrap_text(const std::string& text, std::size_t width) {
  std::string wrapped;
  std::istringstream paragraphs(text);
  std::string paragraph;
  bool first_paragraph = true;
  while (std::getline(paragraphs, paragraph)) {
    if (!first_paragraph) wrapped.push_back('\n');
    first_paragraph = false;
    std::istringstream words(paragraph);
    std::string word, line;
    while (words >> word) {
      if (!line.empty() && columns(line) + 1 + columns(word) > width) {
        wrapped += line + "\n";
        line.clear();
      }
      line += (line.empty() ? "" : " ") + word;
    }
    wrapped += line;
  }
  return wrapped;
}

HelpFormatter::HelpFormatter() { column_width(description_column); }

std::string HelpFormatter::make_option_desc(const CLI::Option* option) const {
  // CLI11 indents each line after a '\n' to the description column.
  return wrap_text(option->get_description(), help_columns - description_column);
}

std::string HelpFormatter::make_description(const CLI::App* app) const {
  const std::string description = app->get_description();
  return description.empty() ? std::string() : wrap_text(description, help_columns) + "\n";
}

}  // namespace wardtone::app
