// SPDX-License-Identifier: MIT
#include "messages.hpp"

#include <cstdio>

#include "wardtone/core/text.hpp"

namespace wardtone::app {
namespace {

std::string line(const char* kind, const std::string& subject, const std::string& message) {
  std::string text = std::string("wardtone: ") + kind + ": ";
  if (!subject.empty()) text += terminal_text(subject) + ": ";
  return text + terminal_text(message) + "\n";
}

}  // namespace

std::string error_line(const std::string& subject, const std::string& message) {
  return line("error", subject, message);
}

void print_error(const std::string& subject, const std::string& message) {
  std::fputs(error_line(subject, message).c_str(), stderr);
}

void print_warning(const std::string& subject, const std::string& warning) {
  std::fputs(line("warning", subject, warning).c_str(), stderr);
}

}  // namespace wardtone::app
