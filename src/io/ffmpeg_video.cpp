// SPDX-License-Identifier: MIT
#include "wardtone/io/ffmpeg_video.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <vector>

#include "formats/cicp.hpp"
#include "io/unlinked_temporary.hpp"
#include "wardtone/core/errors.hpp"
#include "wardtone/io/output_file.hpp"

extern char** environ;

namespace wardtone {
namespace {

// ffmpeg writes the video into this descriptor (as file:/dev/fd/3, which
// reopens it seekable, so MP4's index goes at the front); the program copies
// it into place only after ffmpeg has succeeded.
constexpr int video_descriptor_in_child = 3;

std::string lowercase_extension(const std::string& path) {
  const std::size_t dot = path.rfind('.');
  const std::size_t slash = path.rfind('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return {};
  std::string extension = path.substr(dot + 1);
  std::ranges::transform(extension, extension.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return extension;
}

// A descriptor above the standard three and the child's video slot, so that
// dup2 onto them always makes a new descriptor that survives exec.
int high_descriptor(int descriptor, const std::string& subject) {
  const int high = ::fcntl(descriptor, F_DUPFD_CLOEXEC, 10);
  const int error = errno;
  ::close(descriptor);
  if (high < 0) throw IoError(subject, std::string("cannot make a descriptor for ffmpeg: ") + std::strerror(error));
  return high;
}

// The last line ffmpeg wrote to its error stream: why it stopped.
std::string last_line(int descriptor) {
  std::string text;
  char buffer[4096];
  ssize_t got = 0;
  for (off_t offset = 0; (got = ::pread(descriptor, buffer, sizeof buffer, offset)) > 0; offset += got)
    text.append(buffer, static_cast<std::size_t>(got));
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
  const std::size_t start = text.find_last_of("\r\n");
  text = start == std::string::npos ? text : text.substr(start + 1);
  return text.empty() ? "no message" : text;
}

}  // namespace

struct FfmpegVideo::Process {
  pid_t pid = -1;
  int frames_in = -1;  // the write end of ffmpeg's standard input
  int video = -1;      // unlinked: what ffmpeg has written so far
  int messages = -1;   // unlinked: ffmpeg's standard error

  ~Process() {
    if (frames_in >= 0) ::close(frames_in);
    if (pid > 0) {
      ::kill(pid, SIGTERM);
      int status = 0;
      while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
      }
    }
    for (int descriptor : {video, messages})
      if (descriptor >= 0) ::close(descriptor);
  }
};

VideoEncoding video_encoding_for(const DisplayEncoding& display) {
  if (!display.icc_profile.empty())
    throw UsageError("--video", "a video's colour is tagged by H.273 codes, which a measured --icc monitor has none of; "
                                "give --display");
  VideoEncoding encoding;
  const std::optional<detail::Cicp> cicp = detail::cicp_of(display);
  if (cicp) {
    encoding.primaries = cicp->primaries;
    encoding.transfer = cicp->transfer;
  } else {
    // A pure gamma: H.273 names 2.2 and 2.8 (BT.470 M and B/G); another
    // stays unspecified rather than mislabelled.
    encoding.transfer = display.transfer.gamma == 2.2 ? 4 : display.transfer.gamma == 2.8 ? 5 : 2;
  }
  // BT.2020 frames are converted with BT.2020's non-constant-luminance
  // matrix, everything else with BT.709's.
  encoding.matrix = encoding.primaries == 9 ? 9 : 1;
  const bool wide = display.bits > 8 || display.transfer.kind == TransferFunction::Kind::pq ||
                    display.transfer.kind == TransferFunction::Kind::hlg;
  encoding.codec = wide ? "libx265" : "libx264";
  encoding.pixel_format = wide ? "yuv420p10le" : "yuv420p";
  return encoding;
}

std::string video_container_for(const std::string& path) {
  const std::string extension = lowercase_extension(path);
  if (extension == "mp4" || extension == "m4v") return "mp4";
  if (extension == "mov") return "mov";
  if (extension == "mkv") return "matroska";
  throw UsageError("--video", fmt::format("'{}': expected a .mp4, .m4v, .mov or .mkv file", path));
}

std::string find_ffmpeg() {
  const char* path = std::getenv("PATH");
  std::string folders = path ? path : "/usr/bin:/bin";
  for (std::size_t start = 0; start <= folders.size();) {
    const std::size_t end = std::min(folders.find(':', start), folders.size());
    const std::string folder = folders.substr(start, end - start);
    const std::string candidate = (folder.empty() ? std::string(".") : folder) + "/ffmpeg";
    struct stat status {};
    if (::stat(candidate.c_str(), &status) == 0 && S_ISREG(status.st_mode) && ::access(candidate.c_str(), X_OK) == 0)
      return candidate;
    start = end + 1;
  }
  throw IoError("ffmpeg", "not found on PATH: --video needs the ffmpeg program (Debian: apt-get install ffmpeg)");
}

FfmpegVideo::FfmpegVideo(const std::string& path, double fps, const VideoEncoding& encoding, std::int64_t width,
                         std::int64_t height)
    : process_(std::make_unique<Process>()), path_(path) {
  const std::string container = video_container_for(path);
  const std::string ffmpeg = find_ffmpeg();
  Process& process = *process_;
  process.video = high_descriptor(io::unlinked_temporary(path, "the video while ffmpeg writes it"), path);
  process.messages = high_descriptor(io::unlinked_temporary(path, "ffmpeg's messages"), path);
  int frames_pipe[2];
  if (::pipe2(frames_pipe, O_CLOEXEC) != 0) throw IoError(path, std::string("cannot make a pipe: ") + std::strerror(errno));
  process.frames_in = frames_pipe[1];
  const int frames_out = high_descriptor(frames_pipe[0], path);

  // 4:2:0 needs even sizes: an odd edge gets one more row or column, a copy
  // of the last (a black one would bleed into its neighbours through the
  // shared chroma and the codec's blocks). The matrix and range are given to
  // the scaler too, which would otherwise convert with BT.601's.
  std::string filter;
  if (width % 2 != 0 || height % 2 != 0)
    filter = fmt::format("pad={}:{},fillborders=right={}:bottom={}:mode=smear,", width + width % 2,
                         height + height % 2, width % 2, height % 2);
  filter += fmt::format("scale=out_color_matrix={}:out_range=tv,format={}", encoding.matrix == 9 ? "bt2020" : "bt709",
                        encoding.pixel_format);
  std::vector<std::string> arguments{
      "ffmpeg", "-hide_banner", "-loglevel", "error", "-y", "-f", "image2pipe", "-framerate", fmt::format("{}", fps),
      "-c:v", "png", "-i", "pipe:0", "-vf", filter, "-c:v", encoding.codec, "-pix_fmt", encoding.pixel_format,
      "-crf", "18", "-color_primaries", std::to_string(encoding.primaries), "-color_trc",
      std::to_string(encoding.transfer), "-colorspace", std::to_string(encoding.matrix), "-color_range", "tv"};
  if (container == "mp4" || container == "mov") {
    arguments.insert(arguments.end(), {"-movflags", "+faststart"});
    // HEVC in MP4 as Apple's players want it tagged.
    if (encoding.codec == "libx265") arguments.insert(arguments.end(), {"-tag:v", "hvc1"});
  }
  arguments.insert(arguments.end(), {"-f", container, fmt::format("file:/dev/fd/{}", video_descriptor_in_child)});
  std::vector<char*> argv;
  for (std::string& argument : arguments) argv.push_back(argument.data());
  argv.push_back(nullptr);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, frames_out, STDIN_FILENO);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, process.messages, STDERR_FILENO);
  posix_spawn_file_actions_adddup2(&actions, process.video, video_descriptor_in_child);
  const int spawned = ::posix_spawn(&process.pid, ffmpeg.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(frames_out);
  if (spawned != 0) {
    process.pid = -1;
    throw IoError(path, fmt::format("cannot start {}: {}", ffmpeg, std::strerror(spawned)));
  }
}

FfmpegVideo::~FfmpegVideo() = default;

void FfmpegVideo::add_frame(std::span<const std::uint8_t> png) {
  const auto* bytes = reinterpret_cast<const char*>(png.data());
  std::size_t count = png.size();
  while (count > 0) {
    // SIGPIPE is ignored (remove_temporaries_on_interrupt): a stopped ffmpeg
    // is EPIPE here.
    const ssize_t put = ::write(process_->frames_in, bytes, count);
    if (put < 0) {
      if (errno == EINTR) continue;
      throw IoError(path_, fmt::format("ffmpeg stopped at frame {}: {}", frames_ + 1, last_line(process_->messages)));
    }
    bytes += put;
    count -= static_cast<std::size_t>(put);
  }
  ++frames_;
}

void FfmpegVideo::commit() {
  Process& process = *process_;
  ::close(process.frames_in);
  process.frames_in = -1;
  int status = 0;
  while (::waitpid(process.pid, &status, 0) < 0 && errno == EINTR) {
  }
  process.pid = -1;
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw IoError(path_, "ffmpeg failed: " + last_line(process.messages));
  OutputFile output(path_);
  std::vector<char> buffer(1 << 20);
  ssize_t got = 0;
  for (off_t offset = 0; (got = ::pread(process.video, buffer.data(), buffer.size(), offset)) > 0; offset += got)
    output.write(buffer.data(), static_cast<std::size_t>(got));
  if (got < 0) throw IoError(path_, std::string("cannot read the video back: ") + std::strerror(errno));
  output.commit();
}

}  // namespace wardtone
