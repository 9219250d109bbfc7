// SPDX-License-Identifier: MIT
#pragma once

#include <string>

namespace wardtone::app {

// Every line the program prints about a file goes through here: names and
// messages may hold any bytes, and a terminal must never take them for
// escape sequences (terminal_text).

// "wardtone: error: SUBJECT: message\n" (no "SUBJECT: " when it is empty).
std::string error_line(const std::string& subject, const std::string& message);
void print_error(const std::string& subject, const std::string& message);
// "wardtone: warning: SUBJECT: warning" on standard error.
void print_warning(const std::string& subject, const std::string& warning);

}  // namespace wardtone::app
