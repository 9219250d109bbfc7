// SPDX-License-Identifier: MIT
#include "support/chromium.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <string_view>
#include <vector>

#include "support/command.hpp"

namespace wardtone::testing {
namespace {

std::string shell_quote(const std::string& text) {
  std::string quoted(1, '\'');
  for (char c : text) {
    if (c == '\'')
      quoted.append("'\\''");
    else
      quoted.push_back(c);
  }
  quoted.push_back('\'');
  return quoted;
}

bool executable(const std::filesystem::path& path) {
  std::error_code error;
  return std::filesystem::is_regular_file(path, error) && ::access(path.c_str(), X_OK) == 0;
}

}  // namespace

std::optional<std::filesystem::path> find_chromium() {
  const std::filesystem::path debian("/usr/bin/chromium");
  if (executable(debian)) return debian;
  const char* path = std::getenv("PATH");
  if (path == nullptr) return std::nullopt;
  std::string_view rest(path);
  while (!rest.empty()) {
    const std::size_t colon = rest.find(':');
    const std::string_view directory = rest.substr(0, colon);
    if (!directory.empty()) {
      const std::filesystem::path candidate = std::filesystem::path(directory) / "chromium";
      if (executable(candidate)) return candidate;
    }
    rest = colon == std::string_view::npos ? std::string_view() : rest.substr(colon + 1);
  }
  return std::nullopt;
}

ScreenshotResult chromium_screenshot(const std::filesystem::path& chromium, const std::filesystem::path& page,
                                     const std::filesystem::path& screenshot, int width, int height,
                                     int timeout_seconds) {
  // A profile of its own each time: a shared one would carry state between
  // runs and lock out a parallel test.
  TemporaryDirectory profile;
  const std::vector<std::string> arguments{
      "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
      "--disable-background-networking", "--disable-component-update", "--disable-sync",
      // Containers give /dev/shm a few MiB, too little for the renderer.
      "--disable-dev-shm-usage", "--hide-scrollbars", "--force-device-scale-factor=1",
      "--user-data-dir=" + profile.path().string(),
      "--window-size=" + std::to_string(width) + "," + std::to_string(height), "--screenshot=" + screenshot.string(),
      "file://" + std::filesystem::absolute(page).string()};
  // Appends piece by piece: GCC 12 misreports operator+ chains (-Wrestrict).
  std::string command = "timeout " + std::to_string(timeout_seconds) + " ";
  command.append(shell_quote(chromium.string()));
  for (const std::string& argument : arguments) {
    command.append(" ");
    command.append(shell_quote(argument));
  }
  const std::filesystem::path log = profile / "log";
  command.append(" > ");
  command.append(shell_quote(log.string()));
  command.append(" 2>&1");
  const int status = std::system(command.c_str());
  ScreenshotResult result;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  std::error_code error;
  if (std::filesystem::exists(log, error)) result.log = read_file(log);
  result.ok = result.exit_code == 0 && std::filesystem::exists(screenshot, error);
  return result;
}

}  // namespace wardtone::testing
