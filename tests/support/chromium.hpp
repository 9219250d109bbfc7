// SPDX-License-Identifier: MIT
#pragma once

#include <filesystem>
#include <optional>
#include <string>

namespace wardtone::testing {

// Debian's headless browser, for tests that check how a page renders:
// /usr/bin/chromium, else `chromium` on PATH; nullopt when neither exists
// (the tests then skip).
std::optional<std::filesystem::path> find_chromium();

struct ScreenshotResult {
  bool ok = false;     // exit status 0 and a screenshot written
  int exit_code = -1;  // 124: killed by timeout
  std::string log;     // what Chromium printed, for the failure message
};

// Loads `page` (a local file) in headless Chromium with a fresh profile, no
// network services and no sandbox (tests run as root in containers), and
// writes a width x height PNG screenshot at device scale 1.
ScreenshotResult chromium_screenshot(const std::filesystem::path& chromium, const std::filesystem::path& page,
                                     const std::filesystem::path& screenshot, int width, int height,
                                     int timeout_seconds = 120);

}  // namespace wardtone::testing
