// SPDX-License-Identifier: MIT
// Outputs and inputs that are not regular files (devices, FIFOs, sockets,
// standard streams), signals while outputs are open, replaced files' modes,
// long names: issue #18.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <stdlib.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "support/command.hpp"
#include "support/unix_socket.hpp"
#include "wardtone/core/errors.hpp"
#include "wardtone/io/input_file.hpp"
#include "wardtone/io/output_file.hpp"

namespace wardtone {
namespace {

using namespace std::chrono_literals;
using testing::read_file;
using testing::TemporaryDirectory;
using testing::write_file;
namespace fs = std::filesystem;

bool names_a_fifo(const fs::path& path) {
  struct stat status {};
  return ::lstat(path.c_str(), &status) == 0 && S_ISFIFO(status.st_mode);
}

bool names_a_character_device(const fs::path& path) {
  struct stat status {};
  return ::lstat(path.c_str(), &status) == 0 && S_ISCHR(status.st_mode);
}

unsigned permissions_of(const fs::path& path) {
  struct stat status {};
  if (::stat(path.c_str(), &status) != 0) return ~0u;
  return status.st_mode & 07777;
}

// A FIFO in `directory` and a reader on it (opened without blocking, as no
// writer is there yet); closes the reader on destruction.
struct FifoWithReader {
  explicit FifoWithReader(const fs::path& where) : path(where) {
    if (::mkfifo(path.c_str(), 0600) != 0) throw std::runtime_error("mkfifo failed");
    reader = ::open(path.c_str(), O_RDONLY | O_NONBLOCK);
    if (reader < 0) throw std::runtime_error("cannot open the FIFO's reader");
  }
  ~FifoWithReader() { ::close(reader); }
  // What the FIFO holds now (never waits).
  std::string available() const {
    std::string bytes;
    char chunk[65536];
    for (;;) {
      ssize_t got = ::read(reader, chunk, sizeof chunk);
      if (got <= 0) break;
      bytes.append(chunk, static_cast<std::size_t>(got));
    }
    return bytes;
  }
  fs::path path;
  int reader = -1;
};

// A character device node of our own, the same device as /dev/null (1, 3),
// so that a test that would replace it (the bug) harms nothing of the
// system's. Needs root (CAP_MKNOD) and a folder not mounted nodev.
std::optional<fs::path> own_null_device(const TemporaryDirectory& directory, const std::string& name) {
  const fs::path node = directory / name;
  if (::mknod(node.c_str(), S_IFCHR | 0666, makedev(1, 3)) != 0) return std::nullopt;
  int probe = ::open(node.c_str(), O_WRONLY);
  if (probe < 0) return std::nullopt;
  ::close(probe);
  return node;
}

template <typename Error, typename Action>
std::string message_of(Action&& action) {
  try {
    action();
  } catch (const Error& error) {
    return error.what();
  }
  ADD_FAILURE() << "no error was thrown";
  return {};
}

// Runs `child` in a forked process and returns its wait status.
template <typename Child>
int in_a_child(Child&& child) {
  pid_t pid = ::fork();
  if (pid == 0) {
    child();
    ::_exit(0);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  return status;
}

// --- A. Outputs onto special files -------------------------------------------

TEST(SpecialOutput, AFifoIsWrittenDirectlyAndStaysAFifo) {
  TemporaryDirectory directory;
  FifoWithReader fifo(directory / "out.png");
  {
    OutputFile output(fifo.path.string());
    output.write("picture", 7);
    output.commit();
  }
  EXPECT_EQ(fifo.available(), "picture");
  EXPECT_TRUE(names_a_fifo(fifo.path)) << "the FIFO was replaced";
  EXPECT_EQ(directory.entries(), std::vector<std::string>{"out.png"});
}

TEST(SpecialOutput, AFifoThatNobodyReadsIsAnErrorAtOnce) {
  TemporaryDirectory directory;
  const fs::path fifo = directory / "out.png";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const auto start = std::chrono::steady_clock::now();
  const std::string message = message_of<IoError>([&] { OutputFile output(fifo.string()); });
  EXPECT_NE(message.find("no process is reading the FIFO"), std::string::npos) << message;
  EXPECT_LT(std::chrono::steady_clock::now() - start, 5s);
  EXPECT_TRUE(names_a_fifo(fifo));
  EXPECT_EQ(directory.entries(), std::vector<std::string>{"out.png"});
}

TEST(SpecialOutput, ASeekableOutputOntoAFifoIsSpooledAndCopiedOnCommit) {
  TemporaryDirectory directory;
  FifoWithReader fifo(directory / "out.tif");
  {
    OutputFile output(fifo.path.string(), OutputAccess::seekable);
    EXPECT_TRUE(output.seekable());
    output.write("0123456789", 10);
    output.seek(2);
    output.write("ab", 2);
    output.seek(10);
    output.write(std::string(300'000, 'z').data(), 300'000);  // past the buffer: reaches the spool
    EXPECT_EQ(fifo.available(), "") << "bytes reached the FIFO before the picture was whole";
    // The pipe holds less than the picture: drain it while commit() copies.
    std::string received;
    std::thread drain([&] {
      const auto deadline = std::chrono::steady_clock::now() + 60s;
      while (received.size() < 300'010 && std::chrono::steady_clock::now() < deadline) {
        pollfd readable{fifo.reader, POLLIN, 0};
        ::poll(&readable, 1, 50);
        received += fifo.available();
      }
    });
    output.commit();
    drain.join();
    EXPECT_EQ(received.substr(0, 10), "01ab456789");
    EXPECT_EQ(received.size(), 300'010u);
  }
  EXPECT_TRUE(names_a_fifo(fifo.path));
  EXPECT_EQ(directory.entries(), std::vector<std::string>{"out.tif"});
}

TEST(SpecialOutput, AnAbandonedOutputOntoAFifoLeavesTheFifo) {
  TemporaryDirectory directory;
  FifoWithReader fifo(directory / "out.png");
  {
    OutputFile output(fifo.path.string(), OutputAccess::seekable);
    output.write("partial", 7);
  }
  EXPECT_EQ(fifo.available(), "");  // spooled: nothing of a failed picture arrives
  EXPECT_TRUE(names_a_fifo(fifo.path));
  EXPECT_EQ(directory.entries(), std::vector<std::string>{"out.png"});
}

TEST(SpecialOutput, ACharacterDeviceIsWrittenAndStaysADevice) {
  TemporaryDirectory directory;
  auto node = own_null_device(directory, "null.png");
  if (!node) GTEST_SKIP() << "cannot make a device node here (needs root, a folder not mounted nodev)";
  for (OutputAccess access : {OutputAccess::sequential, OutputAccess::seekable}) {
    OutputFile output(node->string(), access);
    output.write(std::string(600'000, 'x').data(), 600'000);
    if (access == OutputAccess::seekable) output.seek(3);
    output.write("y", 1);
    output.commit();
    EXPECT_TRUE(names_a_character_device(*node)) << "the device node was replaced by a regular file";
  }
  EXPECT_EQ(directory.entries(), std::vector<std::string>{"null.png"});
}

TEST(SpecialOutput, DevNullStaysACharacterDevice) {
  // With the fix this is safe to run as root; the test above shows the
  // regression on a node of its own.
  if (::getuid() != 0) GTEST_SKIP() << "only root could replace /dev/null";
  ASSERT_TRUE(names_a_character_device("/dev/null"));
  OutputFile output("/dev/null");
  output.write("nothing", 7);
  output.commit();
  EXPECT_TRUE(names_a_character_device("/dev/null"));
}

TEST(SpecialOutput, ASocketIsRefusedAndKept) {
  TemporaryDirectory directory;
  const fs::path path = directory / "out.png";
  const testing::BoundSocket listener(path);
  ASSERT_TRUE(listener.bound());
  const std::string message = message_of<IoError>([&] { OutputFile output(path.string()); });
  EXPECT_NE(message.find("is a socket"), std::string::npos) << message;
  struct stat status {};
  ASSERT_EQ(::lstat(path.c_str(), &status), 0);
  EXPECT_TRUE(S_ISSOCK(status.st_mode)) << "the socket was replaced";
  EXPECT_EQ(directory.entries(), std::vector<std::string>{"out.png"});
}

TEST(SpecialOutput, ABlockDeviceIsRefusedAndKept) {
  TemporaryDirectory directory;
  const fs::path node = directory / "disk.png";
  if (::mknod(node.c_str(), S_IFBLK | 0600, makedev(7, 0)) != 0) GTEST_SKIP() << "cannot make a device node here";
  const std::string message = message_of<IoError>([&] { OutputFile output(node.string()); });
  EXPECT_NE(message.find("is a block device"), std::string::npos) << message;
  struct stat status {};
  ASSERT_EQ(::lstat(node.c_str(), &status), 0);
  EXPECT_TRUE(S_ISBLK(status.st_mode)) << "the block device node was replaced";
  EXPECT_EQ(directory.entries(), std::vector<std::string>{"disk.png"});
}

TEST(SpecialOutput, ADirectoryIsRefusedBeforeAnythingIsWritten) {
  TemporaryDirectory directory;
  fs::create_directory(directory / "out.png");
  const std::string message = message_of<IoError>([&] { OutputFile output((directory / "out.png").string()); });
  EXPECT_NE(message.find("is a directory"), std::string::npos) << message;
  EXPECT_EQ(directory.entries(), std::vector<std::string>{"out.png"});
}

TEST(SpecialOutput, ASymbolicLinkIsWrittenThroughAndKept) {
  TemporaryDirectory directory, elsewhere;
  write_file(elsewhere / "real.png", "old");
  ASSERT_EQ(::chmod((elsewhere / "real.png").c_str(), 0640), 0);
  fs::create_symlink(elsewhere / "real.png", directory / "out.png");
  {
    OutputFile output((directory / "out.png").string());
    output.write("new", 3);
    output.commit();
  }
  EXPECT_TRUE(fs::is_symlink(directory / "out.png")) << "the link was replaced by a regular file";
  EXPECT_EQ(read_file(elsewhere / "real.png"), "new");
  EXPECT_EQ(permissions_of(elsewhere / "real.png"), 0640u);
  EXPECT_EQ(directory.entries(), std::vector<std::string>{"out.png"});
  EXPECT_EQ(elsewhere.entries(), std::vector<std::string>{"real.png"});
}

TEST(SpecialOutput, ALinkLikeDevStdoutOntoAFileIsNotReplaced) {
  // /dev/stdout is a link to /proc/self/fd/1; as root, replacing it would
  // break /dev. A link of our own to /proc/self/fd/N stands in for it.
  TemporaryDirectory directory, elsewhere;
  const int descriptor = ::open((elsewhere / "captured.ppm").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  ASSERT_GE(descriptor, 0);
  fs::create_symlink("/proc/self/fd/" + std::to_string(descriptor), directory / "stdout");
  {
    OutputFile output((directory / "stdout").string());
    output.write("picture", 7);
    output.commit();
  }
  ::close(descriptor);
  EXPECT_TRUE(fs::is_symlink(directory / "stdout")) << "the link was replaced by a regular file";
  EXPECT_EQ(directory.entries(), std::vector<std::string>{"stdout"});
  EXPECT_EQ(read_file(elsewhere / "captured.ppm"), "picture");
}

// --- D. A replaced file keeps its mode -------------------------------------------

TEST(ReplacedOutput, KeepsTheOldFilesPermissions) {
  TemporaryDirectory directory;
  for (unsigned mode : {0751u, 0604u, 0600u}) {
    const fs::path destination = directory / "picture.png";
    write_file(destination, "old");
    ASSERT_EQ(::chmod(destination.c_str(), mode), 0);
    {
      OutputFile output(destination.string());
      output.write("new", 3);
      output.commit();
    }
    EXPECT_EQ(read_file(destination), "new");
    EXPECT_EQ(permissions_of(destination), mode) << std::oct << "mode " << mode;
  }
}

TEST(ReplacedOutput, ANewFileTakesTheUmask) {
  TemporaryDirectory directory;
  const mode_t previous = ::umask(027);
  {
    OutputFile output((directory / "picture.png").string());
    output.write("new", 3);
    output.commit();
  }
  ::umask(previous);
  EXPECT_EQ(permissions_of(directory / "picture.png"), 0640u);
}

TEST(ReplacedOutput, OtherHardLinksKeepTheOldContent) {
  // Documented behaviour: rename() replaces the name, not the file.
  TemporaryDirectory directory;
  write_file(directory / "picture.png", "old");
  fs::create_hard_link(directory / "picture.png", directory / "link.png");
  {
    OutputFile output((directory / "picture.png").string());
    output.write("new", 3);
    output.commit();
  }
  EXPECT_EQ(read_file(directory / "picture.png"), "new");
  EXPECT_EQ(read_file(directory / "link.png"), "old");
}

// --- E. Names near NAME_MAX ------------------------------------------------------

TEST(LongOutputName, ANameThatLeavesNoRoomForASuffixStillWorks) {
  TemporaryDirectory directory;
  const long name_max = ::pathconf(directory.path().c_str(), _PC_NAME_MAX);
  ASSERT_GT(name_max, 20);
  for (long length : {name_max - 6, name_max - 1, name_max}) {
    const std::string name = std::string(static_cast<std::size_t>(length) - 4, 'n') + ".png";
    const fs::path destination = directory / name;
    {
      OutputFile output(destination.string());
      output.write("bytes", 5);
      const auto entries = directory.entries();
      ASSERT_EQ(entries.size(), 1u);
      EXPECT_EQ(entries[0].rfind(".wardtone-", 0), 0u) << entries[0];  // the short temporary, same folder
      output.commit();
    }
    EXPECT_EQ(read_file(destination), "bytes");
    EXPECT_EQ(directory.entries(), std::vector<std::string>{name});
    fs::remove(destination);
  }
}

TEST(LongOutputName, AnAbandonedOutputWithALongNameLeavesNoTemporary) {
  TemporaryDirectory directory;
  const std::string name = std::string(245, 'n') + ".png";
  {
    OutputFile output((directory / name).string());
    output.write("bytes", 5);
  }
  EXPECT_TRUE(directory.entries().empty());
}

// --- C. Signals ------------------------------------------------------------------

TEST(OutputSignals, SighupRemovesTheTemporaryAndEndsTheProcess) {
  TemporaryDirectory directory;
  const int status = in_a_child([&] {
    ::signal(SIGHUP, SIG_DFL);
    remove_temporaries_on_interrupt();
    OutputFile output((directory / "picture.png").string());
    output.write("partial", 7);
    ::raise(SIGHUP);
    ::_exit(99);  // not reached
  });
  ASSERT_TRUE(WIFSIGNALED(status)) << "status " << status;
  EXPECT_EQ(WTERMSIG(status), SIGHUP);
  EXPECT_TRUE(directory.entries().empty()) << directory.entries()[0];
}

TEST(OutputSignals, AnIgnoredSighupStaysIgnored) {
  const int status = in_a_child([] {
    ::signal(SIGHUP, SIG_IGN);  // as under nohup
    remove_temporaries_on_interrupt();
    ::raise(SIGHUP);
    ::_exit(5);
  });
  ASSERT_TRUE(WIFEXITED(status)) << "status " << status;
  EXPECT_EQ(WEXITSTATUS(status), 5);
}

TEST(OutputSignals, AFileSizeLimitIsAnIoErrorAndLeavesNoTemporary) {
  TemporaryDirectory directory;
  const fs::path report = directory / "message";
  const int status = in_a_child([&] {
    remove_temporaries_on_interrupt();
    rlimit limit{4096, 4096};
    ::setrlimit(RLIMIT_FSIZE, &limit);
    try {
      OutputFile output((directory / "picture.png").string());
      output.write(std::string(1'000'000, 'x').data(), 1'000'000);
      output.commit();
    } catch (const IoError& error) {
      limit = {RLIM_INFINITY, RLIM_INFINITY};
      ::setrlimit(RLIMIT_FSIZE, &limit);
      write_file(report, error.what());
      ::_exit(3);
    }
    ::_exit(4);
  });
  ASSERT_TRUE(WIFEXITED(status)) << (WIFSIGNALED(status) ? "killed by signal " + std::to_string(WTERMSIG(status)) : "");
  EXPECT_EQ(WEXITSTATUS(status), 3);
  EXPECT_NE(read_file(report).find("File too large"), std::string::npos) << read_file(report);
  EXPECT_EQ(directory.entries(), std::vector<std::string>{"message"});
}

TEST(OutputSignals, AClosedPipeOnStandardOutputIsAnIoError) {
  TemporaryDirectory directory;
  const fs::path report = directory / "message";
  const int status = in_a_child([&] {
    remove_temporaries_on_interrupt();
    int ends[2];
    if (::pipe(ends) != 0) ::_exit(10);
    ::close(ends[0]);
    ::dup2(ends[1], STDOUT_FILENO);
    try {
      OutputFile output("-");
      output.write(std::string(1'000'000, 'x').data(), 1'000'000);
      output.commit();
    } catch (const IoError& error) {
      write_file(report, error.what());
      ::_exit(3);
    }
    ::_exit(4);
  });
  ASSERT_TRUE(WIFEXITED(status)) << (WIFSIGNALED(status) ? "killed by signal " + std::to_string(WTERMSIG(status)) : "");
  EXPECT_EQ(WEXITSTATUS(status), 3);
  EXPECT_NE(read_file(report).find("Broken pipe"), std::string::npos) << read_file(report);
}

// --- B. Inputs that could hang or never end --------------------------------------

TEST(SpecialInput, AFifoWithoutAWriterIsAnErrorAfterTheWait) {
  TemporaryDirectory directory;
  const fs::path fifo = directory / "in.hdr";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const auto start = std::chrono::steady_clock::now();
  const std::string message =
      message_of<IoError>([&] { InputFile::open(fifo.string(), default_spool_limit, 300ms); });
  const auto waited = std::chrono::steady_clock::now() - start;
  EXPECT_NE(message.find("in.hdr: no process is writing to the FIFO (waited 0.3 s)"), std::string::npos) << message;
  EXPECT_GE(waited, 300ms);
  EXPECT_LT(waited, 10s);
}

TEST(SpecialInput, AWriterThatComesWithinTheWaitIsRead) {
  TemporaryDirectory directory;
  const fs::path fifo = directory / "in.hdr";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const std::string bytes(200'000, 'p');  // more than a pipe holds: read while written
  std::thread writer([&] {
    std::this_thread::sleep_for(100ms);
    int descriptor = ::open(fifo.c_str(), O_WRONLY);  // waits for the reader
    for (std::size_t done = 0; done < bytes.size();) {
      ssize_t put = ::write(descriptor, bytes.data() + done, bytes.size() - done);
      if (put <= 0) break;
      done += static_cast<std::size_t>(put);
    }
    ::close(descriptor);
  });
  InputFile input = InputFile::open(fifo.string(), default_spool_limit, 5s);
  writer.join();
  ASSERT_EQ(input.size(), bytes.size());
  std::string got(bytes.size(), '\0');
  EXPECT_EQ(input.read(got.data(), got.size()), bytes.size());
  EXPECT_EQ(got, bytes);
}

TEST(SpecialInput, AWriterThatIsThereIsWaitedForPastTheBound) {
  // The bound is for a writer to appear, not for a slow one to finish.
  TemporaryDirectory directory;
  const fs::path fifo = directory / "in.hdr";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::thread writer([&] {
    int descriptor = ::open(fifo.c_str(), O_WRONLY);
    std::this_thread::sleep_for(700ms);
    if (::write(descriptor, "late", 4) != 4) ADD_FAILURE() << "the late write failed";
    ::close(descriptor);
  });
  InputFile input = InputFile::open(fifo.string(), default_spool_limit, 200ms);
  writer.join();
  EXPECT_EQ(input.size(), 4u);
}

TEST(SpecialInput, AWriterThatWritesNothingGivesAnEmptyInput) {
  TemporaryDirectory directory;
  const fs::path fifo = directory / "in.hdr";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::thread writer([&] { ::close(::open(fifo.c_str(), O_WRONLY)); });
  const auto start = std::chrono::steady_clock::now();
  InputFile input = InputFile::open(fifo.string(), default_spool_limit, 5s);
  writer.join();
  EXPECT_EQ(input.size(), 0u);
  EXPECT_LT(std::chrono::steady_clock::now() - start, 4s);
}

TEST(SpecialInput, ADeviceWithNothingToReadIsAnErrorAfterTheWait) {
  // A terminal with no input: the side of a pseudo-terminal that a program reads.
  int master = ::posix_openpt(O_RDWR | O_NOCTTY);
  if (master < 0 || ::grantpt(master) != 0 || ::unlockpt(master) != 0) GTEST_SKIP() << "no pseudo-terminals here";
  const std::string terminal = ::ptsname(master);
  const std::string message = message_of<IoError>([&] { InputFile::open(terminal, default_spool_limit, 200ms); });
  EXPECT_NE(message.find("the device gave nothing to read in 0.2 s"), std::string::npos) << message;
  ::close(master);
}

TEST(SpecialInput, AnEndlessDeviceStopsAtTheSpoolLimit) {
  const auto start = std::chrono::steady_clock::now();
  const std::string message = message_of<LimitExceeded>([] { InputFile::open("/dev/zero", 1 << 20); });
  EXPECT_EQ(message.rfind("/dev/zero: goes on past 1048576 bytes", 0), 0u) << message;
  EXPECT_LT(std::chrono::steady_clock::now() - start, 10s);
}

// Runs `action` with standard input replaced by the read end of a pipe that
// holds `bytes` (less than a pipe holds) and whose write end is closed, or
// with standard input closed when `bytes` is empty.
template <typename Action>
void with_standard_input(const std::optional<std::string>& bytes, Action&& action) {
  const int saved = ::dup(STDIN_FILENO);
  ASSERT_GE(saved, 0);
  if (bytes) {
    int ends[2];
    ASSERT_EQ(::pipe(ends), 0);
    ASSERT_EQ(::write(ends[1], bytes->data(), bytes->size()), static_cast<ssize_t>(bytes->size()));
    ::close(ends[1]);
    ::dup2(ends[0], STDIN_FILENO);
    ::close(ends[0]);
  } else {
    ::close(STDIN_FILENO);
  }
  action();
  ::dup2(saved, STDIN_FILENO);
  ::close(saved);
}

TEST(SpecialInput, StandardInputIsSpooledUpToTheLimitAndNoFurther) {
  const std::string bytes(60'000, 's');
  with_standard_input(bytes, [&] { EXPECT_EQ(InputFile::open("-", bytes.size()).size(), bytes.size()); });
  with_standard_input(bytes, [&] {
    const std::string message = message_of<LimitExceeded>([&] { InputFile::open("-", bytes.size() - 1); });
    EXPECT_EQ(message.rfind("-: goes on past 59999 bytes", 0), 0u) << message;
  });
}

TEST(SpecialInput, AStreamIsCheckedOnItsFirstBytesBeforeItIsSpooled) {
  // /dev/zero never ends: a check that refuses it must run after 4096 bytes,
  // not after the 64 GiB limit.
  std::size_t seen = 0;
  const std::string message = message_of<Unsupported>([&] {
    InputFile::open("/dev/zero", default_spool_limit, default_writer_wait, [&](std::span<const unsigned char> bytes) {
      seen = bytes.size();
      if (std::ranges::all_of(bytes, [](unsigned char b) { return b == 0; }))
        throw Unsupported("/dev/zero", "only zeros");
    });
  });
  EXPECT_EQ(message, "/dev/zero: only zeros");
  EXPECT_EQ(seen, stream_check_bytes);
}

TEST(SpecialInput, AShortStreamIsCheckedOnAllItHas) {
  const std::string bytes(100, 'b');
  std::string checked;
  with_standard_input(bytes, [&] {
    InputFile input = InputFile::open("-", default_spool_limit, default_writer_wait,
                                      [&](std::span<const unsigned char> first) { checked.assign(first.begin(), first.end()); });
    EXPECT_EQ(input.size(), bytes.size());
  });
  EXPECT_EQ(checked, bytes);
}

TEST(SpecialInput, ClosedStandardInputIsAnIoError) {
  with_standard_input(std::nullopt, [] {
    const std::string message = message_of<IoError>([] { InputFile::open("-"); });
    EXPECT_EQ(message, "-: standard input is closed");
  });
}

TEST(SpecialInput, RegularFilesAreNotLimited) {
  TemporaryDirectory directory;
  write_file(directory / "in.hdr", std::string(5000, 'r'));
  EXPECT_EQ(InputFile::open((directory / "in.hdr").string(), 10).size(), 5000u);
}

TEST(SpoolLimit, IsDerivedFromThePixelLimitAndSaturates) {
  EXPECT_EQ(spool_limit_for(1000), 1000 * spool_bytes_per_pixel + spool_header_allowance);
  EXPECT_EQ(spool_limit_for(0), spool_header_allowance);
  EXPECT_EQ(spool_limit_for(-5), spool_header_allowance);
  EXPECT_EQ(spool_limit_for(std::int64_t{1} << 62), std::numeric_limits<std::uint64_t>::max());
  static_assert(spool_limit_for(std::int64_t{1} << 36) == (std::uint64_t{1} << 41) + (std::uint64_t{64} << 20));
}

}  // namespace
}  // namespace wardtone
