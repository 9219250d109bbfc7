// SPDX-License-Identifier: MIT
#include "support/interrupted_run.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include "support/command.hpp"

namespace wardtone::testing {

void expect_signal_removes_temporary(int signal_number) {
  TemporaryDirectory directory;
  // 36 megapixels in a few kilobytes of new RLE: slow enough to render that
  // the signal arrives while the output's temporary is being written.
  const int width = 6000, height = 6000;
  std::string bytes = fmt::format("#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y {} +X {}\n", height, width);
  std::string line{2, 2, static_cast<char>(width >> 8), static_cast<char>(width & 0xFF)};
  for (int component = 0; component < 4; ++component) {
    for (int left = width; left > 0; left -= 127) {
      line.push_back(static_cast<char>(128 + std::min(left, 127)));
      line.push_back(static_cast<char>(component == 3 ? 129 : 100));
    }
  }
  for (int row = 0; row < height; ++row) bytes += line;
  write_file(directory / "large.hdr", bytes);

  pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::signal(signal_number, SIG_DFL);
    int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, STDERR_FILENO);
    ::execl(WARDTONE_EXECUTABLE, "wardtone", (directory / "large.hdr").c_str(), "-o",
            (directory / "out.png").c_str(), nullptr);
    ::_exit(127);
  }
  // Wait (on a loaded machine, possibly long) for the temporary to appear.
  bool temporary_seen = false, exited_early = false;
  int status = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(90);
  while (!temporary_seen && std::chrono::steady_clock::now() < deadline) {
    for (const auto& name : directory.entries()) temporary_seen |= name.rfind("out.png.wardtone-", 0) == 0;
    if (temporary_seen) break;
    if (::waitpid(child, &status, WNOHANG) == child) {
      exited_early = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
  ASSERT_FALSE(exited_early) << "the conversion ended before its output's temporary was seen";
  ::kill(child, signal_number);
  ::waitpid(child, &status, 0);
  ASSERT_TRUE(temporary_seen);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the conversion finished before the signal";
  EXPECT_EQ(WTERMSIG(status), signal_number);
  EXPECT_EQ(directory.entries(), std::vector<std::string>{"large.hdr"});
}

}  // namespace wardtone::testing
