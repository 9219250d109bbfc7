// SPDX-License-Identifier: MIT
// The command line with outputs and inputs that are not regular files,
// signals and limits while outputs are open, replaced files' modes, long
// names: issue #18.
#include <fcntl.h>
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "support/command.hpp"
#include "support/interrupted_run.hpp"
#include "support/unix_socket.hpp"
#include "wardtone/config.hpp"

namespace wardtone {
namespace {

using namespace std::chrono_literals;
using testing::read_file;
using testing::run_wardtone;
using testing::TemporaryDirectory;
using testing::write_file;
namespace fs = std::filesystem;

const std::string sample = std::string(WARDTONE_SOURCE_DIR) + "/sample/daylit_room.hdr";

std::string quoted(const std::string& text) {
  std::string result = "'";
  for (char c : text) result += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return result + "'";
}

// Runs a shell command line; its exit status, 128 + N when signal N ended it.
int shell(const std::string& command) {
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

mode_t kind_of(const fs::path& path) {
  struct stat status {};
  if (::lstat(path.c_str(), &status) != 0) return 0;
  return status.st_mode & S_IFMT;
}

// A FIFO whose reader collects whatever arrives until stop() (after the
// writer has finished).
class DrainedFifo {
 public:
  explicit DrainedFifo(fs::path path) : path_(std::move(path)) {
    if (::mkfifo(path_.c_str(), 0600) != 0) throw std::runtime_error("mkfifo failed");
    reader_ = ::open(path_.c_str(), O_RDONLY | O_NONBLOCK);
    if (reader_ < 0) throw std::runtime_error("cannot open the FIFO's reader");
    thread_ = std::thread([this] {
      while (!stopping_) {
        pollfd readable{reader_, POLLIN, 0};
        ::poll(&readable, 1, 20);
        take();
      }
      take();
    });
  }
  ~DrainedFifo() {
    if (thread_.joinable()) stop();
    ::close(reader_);
  }
  const fs::path& path() const { return path_; }
  std::string stop() {
    stopping_ = true;
    thread_.join();
    return bytes_;
  }

 private:
  void take() {
    char chunk[65536];
    for (;;) {
      ssize_t got = ::read(reader_, chunk, sizeof chunk);
      if (got <= 0) return;
      bytes_.append(chunk, static_cast<std::size_t>(got));
    }
  }

  fs::path path_;
  int reader_ = -1;
  std::atomic<bool> stopping_{false};
  std::string bytes_;
  std::thread thread_;
};

// --- A. Outputs onto special files -------------------------------------------

TEST(CliSpecialOutput, AFifoIsWrittenThroughAndStaysAFifo) {
  TemporaryDirectory directory;
  DrainedFifo fifo(directory / "out.ppm");
  auto result = run_wardtone({sample, "-o", fifo.path().string()});
  const std::string bytes = fifo.stop();
  EXPECT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(bytes.rfind("P6", 0), 0u);
  EXPECT_GT(bytes.size(), 384u * 256u * 3u);
  EXPECT_EQ(kind_of(fifo.path()), S_IFIFO) << "the FIFO was replaced";
  EXPECT_EQ(directory.entries(), std::vector<std::string>{"out.ppm"});
}

#if WARDTONE_WITH_TIFF
TEST(CliSpecialOutput, ASeekableFormatOntoAFifoIsSpooledThenCopied) {
  TemporaryDirectory directory;
  DrainedFifo fifo(directory / "out.tif");
  auto result = run_wardtone({sample, "-o", fifo.path().string()});
  const std::string bytes = fifo.stop();
  EXPECT_EQ(result.exit_code, 0) << result.err;
  ASSERT_GE(bytes.size(), 4u);
  EXPECT_TRUE(bytes.substr(0, 4) == std::string("II*\0", 4) || bytes.substr(0, 4) == std::string("MM\0*", 4));
  EXPECT_EQ(kind_of(fifo.path()), S_IFIFO);
  EXPECT_EQ(directory.entries(), std::vector<std::string>{"out.tif"});
}
#endif

TEST(CliSpecialOutput, AFifoThatNobodyReadsIsAnError) {
  TemporaryDirectory directory;
  const fs::path fifo = directory / "out.png";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  auto result = run_wardtone({sample, "-o", fifo.string()});
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_EQ(result.err, "wardtone: error: " + fifo.string() + ": no process is reading the FIFO\n");
  EXPECT_EQ(kind_of(fifo), S_IFIFO);
  EXPECT_EQ(directory.entries(), std::vector<std::string>{"out.png"});
}

TEST(CliSpecialOutput, ACharacterDeviceIsWrittenAndStaysADevice) {
  // A node of its own for /dev/null's device (1, 3): were the bug back, it
  // would replace this node and not the system's /dev/null.
  TemporaryDirectory directory;
  std::vector<std::string> names = {"null.ppm", "null.png"};
#if WARDTONE_WITH_TIFF
  names.push_back("null.tif");  // seekable: spooled, then copied to the device
#endif
  for (const std::string& name : names) {
    const fs::path node = directory / name;
    if (::mknod(node.c_str(), S_IFCHR | 0666, makedev(1, 3)) != 0) GTEST_SKIP() << "cannot make a device node here";
    int probe = ::open(node.c_str(), O_WRONLY);
    if (probe < 0) GTEST_SKIP() << "device nodes cannot be opened here (nodev)";
    ::close(probe);
    auto result = run_wardtone({sample, "-o", node.string()});
    EXPECT_EQ(result.exit_code, 0) << name << ": " << result.err;
    EXPECT_EQ(kind_of(node), S_IFCHR) << name << " was replaced by a regular file";
  }
  EXPECT_EQ(directory.entries().size(), names.size());
}

TEST(CliSpecialOutput, ASocketIsRefused) {
  TemporaryDirectory directory;
  const fs::path path = directory / "out.png";
  const testing::BoundSocket listener(path);
  ASSERT_TRUE(listener.bound());
  auto result = run_wardtone({sample, "-o", path.string()});
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_NE(result.err.find(path.string() + ": is a socket"), std::string::npos) << result.err;
  EXPECT_EQ(kind_of(path), S_IFSOCK);
}

// --- B. Inputs that could hang or never end --------------------------------------

TEST(CliSpecialInput, ABatchWithAFifoThatNobodyWritesEnds) {
  TemporaryDirectory in, out;
  const fs::path fifo = in / "waiting.hdr";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const auto start = std::chrono::steady_clock::now();
  // timeout(1): were the bug back, the test fails instead of hanging.
  const int status = shell(fmt::format("timeout 90 {} {} {} -O {} 2> {}", quoted(WARDTONE_EXECUTABLE),
                                       quoted(fifo.string()), quoted(sample), quoted(out.path().string()),
                                       quoted((out / "err").string())));
  const auto waited = std::chrono::steady_clock::now() - start;
  const std::string err = read_file(out / "err");
  EXPECT_EQ(status, 1) << err;
  EXPECT_NE(err.find("wardtone: error: " + fifo.string() + ": no process is writing to the FIFO (waited 10 s)"),
            std::string::npos)
      << err;
  EXPECT_NE(err.find("1 of 2 converted, 1 failed"), std::string::npos) << err;
  EXPECT_TRUE(fs::exists(out / "daylit_room.png"));
  EXPECT_FALSE(fs::exists(out / "waiting.png"));
  EXPECT_GE(waited, 9s);
  EXPECT_EQ(kind_of(fifo), S_IFIFO);
}

TEST(CliSpecialInput, ClosedStandardInputSaysSo) {
  TemporaryDirectory directory;
  auto result = run_wardtone({"-", "-o", (directory / "out.png").string()}, "", "exec 0<&-");
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_EQ(result.err, "wardtone: error: -: standard input is closed\n");
  EXPECT_TRUE(directory.entries().empty());
}

// --- C. Signals and limits -------------------------------------------------------

TEST(CliSignals, AFileSizeLimitIsReportedAndLeavesNoTemporary) {
  TemporaryDirectory directory;
  // ulimit -f counts blocks of 512 or 1024 bytes: far less than the 295 KB PPM.
  auto result = run_wardtone({sample, "-o", (directory / "out.ppm").string()}, "", "ulimit -f 16");
  EXPECT_EQ(result.exit_code, 1) << "killed by SIGXFSZ?";
  EXPECT_NE(result.err.find("wardtone: error: " + (directory / "out.ppm").string() + ": write failed: File too large"),
            std::string::npos)
      << result.err;
  EXPECT_TRUE(directory.entries().empty()) << directory.entries()[0];
}

TEST(CliSignals, AFileSizeLimitWhileSpoolingAnEndlessInputIsReported) {
  TemporaryDirectory directory, stream;
  // An endless stream that starts like a Radiance picture, so that it passes
  // the first-bytes check and fills the spool up to the file-size limit.
  const std::string fifo = (stream / "endless").string();
  auto result = run_wardtone({"-", "-o", (directory / "out.png").string()}, "",
                             "mkfifo " + fifo + " && { { printf '#?RADIANCE\\n'; cat /dev/zero; } > " + fifo +
                                 " & } && ulimit -f 256 && exec 0< " + fifo);
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_NE(result.err.find("wardtone: error: -: cannot spool the input to a temporary file: File too large"),
            std::string::npos)
      << result.err;
  EXPECT_TRUE(directory.entries().empty());
}

TEST(CliSpecialInput, AnEndlessStreamThatIsNoPictureIsRefusedOnItsFirstBytes) {
  TemporaryDirectory directory;
  const auto start = std::chrono::steady_clock::now();
  auto result = run_wardtone({"/dev/zero", "-o", (directory / "out.png").string()});
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_EQ(result.err.rfind("wardtone: error: /dev/zero: not a picture wardtone reads; it reads ", 0), 0u)
      << result.err;
  // Long before 64 GiB of zeros could be copied (a second or more on any disk).
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(5));
  EXPECT_TRUE(directory.entries().empty());
  TemporaryDirectory source;
  write_file(source / "text", std::string(10000, '\x01'));
  auto text = run_wardtone({"-", "-o", (directory / "out.png").string()}, (source / "text").string());
  EXPECT_EQ(text.exit_code, 1);
  EXPECT_EQ(text.err.rfind("wardtone: error: -: not a picture wardtone reads", 0), 0u) << text.err;
}

TEST(CliSignals, AReaderThatGoesAwayIsAnErrorNotASilentDeath) {
  TemporaryDirectory directory;
  // `true` reads nothing and exits: the conversion's writes get EPIPE.
  const int status = shell(fmt::format("{{ {} {} -o - --format ppm 2> {}; echo $? > {}; }} | true",
                                       quoted(WARDTONE_EXECUTABLE), quoted(sample), quoted((directory / "err").string()),
                                       quoted((directory / "status").string())));
  EXPECT_EQ(status, 0);
  EXPECT_EQ(read_file(directory / "status"), "1\n") << "141 is a death by SIGPIPE";
  EXPECT_NE(read_file(directory / "err").find("wardtone: error: -: write failed: Broken pipe"), std::string::npos)
      << read_file(directory / "err");
}

TEST(CliSignals, SighupRemovesTheTemporary) {
  testing::expect_signal_removes_temporary(SIGHUP);
}

// --- D. A replaced output keeps its mode -----------------------------------------

TEST(CliReplacedOutput, KeepsItsPermissions) {
  TemporaryDirectory directory;
  const fs::path out = directory / "out.png";
  write_file(out, "old");
  ASSERT_EQ(::chmod(out.c_str(), 0751), 0);
  auto result = run_wardtone({sample, "-o", out.string()});
  EXPECT_EQ(result.exit_code, 0) << result.err;
  struct stat status {};
  ASSERT_EQ(::stat(out.c_str(), &status), 0);
  EXPECT_EQ(status.st_mode & 07777, 0751u);
  EXPECT_NE(read_file(out), "old");
}

// --- E. Names near NAME_MAX ------------------------------------------------------

TEST(CliLongOutputName, A249CharacterNameIsWritten) {
  TemporaryDirectory directory;
  const std::string name = std::string(245, 'n') + ".png";
  auto result = run_wardtone({sample, "-o", (directory / name).string()});
  EXPECT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(directory.entries(), std::vector<std::string>{name});
}

}  // namespace
}  // namespace wardtone
