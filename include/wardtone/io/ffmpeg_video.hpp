// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// A video made of display frames by the ffmpeg program (--video): frames go
/// to it as PNG bytes in order, and the file appears whole when it commits,
/// or not at all. ffmpeg is a program, not a library, here: libavcodec's API
/// changes with every major version, while its command line has stayed the
/// same for a decade, and Debian's `ffmpeg` package carries the encoders.
#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "wardtone/core/display.hpp"

namespace wardtone {

/// How the frames are encoded: H.264 8-bit for an SDR display, 10-bit HEVC
/// for PQ, HLG and deeper-than-8-bit displays; the colour tags follow the
/// display (H.273 code points).
struct VideoEncoding {
  std::string codec;         ///< ffmpeg encoder: "libx264" or "libx265"
  std::string pixel_format;  ///< "yuv420p" or "yuv420p10le"
  int primaries = 1, transfer = 13, matrix = 1;  ///< H.273 colour_primaries, transfer_characteristics, matrix
};
/// The encoding for frames shown on `display`. Throws UsageError (naming
/// --video) for a display H.273 has no codes for (a measured --icc monitor).
VideoEncoding video_encoding_for(const DisplayEncoding& display);

/// The container for `path`'s extension (.mp4, .m4v, .mov, .mkv), as
/// ffmpeg's -f names it; UsageError naming --video otherwise.
std::string video_container_for(const std::string& path);

/// The ffmpeg on PATH, or IoError naming "ffmpeg" that says how to install it.
std::string find_ffmpeg();

class FfmpegVideo {
 public:
  /// Starts ffmpeg writing `path` (container from its extension) at `fps`,
  /// for frames of width x height.
  FfmpegVideo(const std::string& path, double fps, const VideoEncoding& encoding, std::int64_t width,
              std::int64_t height);
  FfmpegVideo(const FfmpegVideo&) = delete;
  FfmpegVideo& operator=(const FfmpegVideo&) = delete;
  /// Without commit(): ffmpeg is stopped and nothing is written.
  ~FfmpegVideo();

  /// The next frame, a whole PNG file. IoError naming the video when ffmpeg
  /// has stopped (its last message in the error).
  void add_frame(std::span<const std::uint8_t> png);
  /// Ends the stream, waits for ffmpeg and puts the file in place; IoError
  /// naming the video, with ffmpeg's last message, when it failed.
  void commit();

 private:
  struct Process;
  std::unique_ptr<Process> process_;
  std::string path_;
  std::int64_t frames_ = 0;
};

}  // namespace wardtone
