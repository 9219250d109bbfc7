// SPDX-License-Identifier: MIT
// --video: the sequence's frames as one video made by ffmpeg, checked by
// decoding it again with ffmpeg and comparing with the frames' own PNGs
// (decoded by ffmpeg too, so that both sides share one RGB path).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "support/command.hpp"
#include "support/external_tool.hpp"
#include "support/picture_bytes.hpp"

namespace wardtone {
namespace {

using testing::find_tool;
using testing::read_file;
using testing::run_tool;
using testing::run_wardtone;
using testing::shell_quoted;
using testing::TemporaryDirectory;
using testing::write_file;

// Three 34×22 frames of rising grey (odd sizes: the video pads to even).
void write_frames(const TemporaryDirectory& directory) {
  for (int k = 0; k < 3; ++k)
    write_file(directory / fmt::format("v_{}.hdr", k), testing::grey_radiance(33, 21, 140 + 40 * k, 128 + 3 * k));
}

// Raw RGB24 of frame `frame` of `file`, decoded by ffmpeg.
std::string rgb24(const std::filesystem::path& file, int frame) {
  const auto result =
      run_tool(fmt::format("ffmpeg -v error -i {} -vf 'select=eq(n\\,{}),format=rgb24,crop=33:21:0:0' -frames:v 1 -pix_fmt rgb24 "
                           "-f rawvideo -",
                           shell_quoted(file), frame));
  EXPECT_EQ(result.exit_code, 0) << result.output;
  return result.output;
}

TEST(CliSequenceVideo, TheVideoShowsTheFrames) {
  if (!find_tool("ffmpeg") || !find_tool("ffprobe")) GTEST_SKIP() << "ffmpeg is not installed";
  TemporaryDirectory in, out;
  write_frames(in);
  const auto video = out / "walk.mp4";
  const auto result = run_wardtone({"--sequence", (in / "v_%d.hdr").string(), "-o", (out / "v_%d.png").string(),
                                    "--video", video.string(), "--fps", "12.5"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const auto probe = run_tool(fmt::format("ffprobe -v error -count_frames -show_entries stream=codec_name,pix_fmt,"
                                          "nb_read_frames,r_frame_rate,color_transfer,color_primaries -of "
                                          "default=nw=1 {}",
                                          shell_quoted(video)));
  for (const char* line : {"codec_name=h264", "pix_fmt=yuv420p", "nb_read_frames=3", "r_frame_rate=25/2",
                           "color_transfer=iec61966-2-1", "color_primaries=bt709"})
    EXPECT_NE(probe.output.find(line), std::string::npos) << line << " in\n" << probe.output;
  for (int k = 0; k < 3; ++k) {
    const std::string from_video = rgb24(video, k);
    const std::string from_frame = rgb24(out / fmt::format("v_{}.png", k), 0);
    ASSERT_EQ(from_video.size(), 33u * 21u * 3u);
    ASSERT_EQ(from_frame.size(), from_video.size());
    // A flat grey survives 4:2:0 and H.264 at CRF 18 within a few codes.
    for (std::size_t i = 0; i < from_frame.size(); ++i)
      ASSERT_NEAR(static_cast<unsigned char>(from_video[i]), static_cast<unsigned char>(from_frame[i]), 3) << k;
  }
  EXPECT_NE(rgb24(video, 0), rgb24(video, 2));  // the frames differ, and the video keeps their order
}

TEST(CliSequenceVideo, PqFramesMakeTenBitHevc) {
  if (!find_tool("ffmpeg") || !find_tool("ffprobe")) GTEST_SKIP() << "ffmpeg is not installed";
  TemporaryDirectory in, out;
  write_frames(in);
  const auto video = out / "walk.mkv";
  const auto result =
      run_wardtone({"--sequence", (in / "v_%d.hdr").string(), "--video", video.string(), "--display", "bt2100-pq"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const auto probe = run_tool(fmt::format(
      "ffprobe -v error -show_entries stream=codec_name,pix_fmt,color_transfer,color_primaries -of default=nw=1 {}",
      shell_quoted(video)));
  for (const char* line : {"codec_name=hevc", "pix_fmt=yuv420p10le", "color_transfer=smpte2084",
                           "color_primaries=bt2020"})
    EXPECT_NE(probe.output.find(line), std::string::npos) << line << " in\n" << probe.output;
  EXPECT_FALSE(std::filesystem::exists(out / "v_0.png"));  // no -o: the video alone
}

TEST(CliSequenceVideo, AFailingFfmpegLeavesNoVideoAndSaysWhy) {
  TemporaryDirectory in, out, tools;
  write_frames(in);
  write_file(tools / "ffmpeg", "#!/bin/sh\necho 'Unknown encoder libx264' >&2\nexit 1\n");
  std::filesystem::permissions(tools / "ffmpeg", std::filesystem::perms::owner_all);
  const auto result = run_wardtone({"--sequence", (in / "v_%d.hdr").string(), "--video", (out / "a.mp4").string()},
                                   "", "export PATH=" + shell_quoted(tools.path()) + ":$PATH");
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_EQ(result.err.rfind("wardtone: error: " + (out / "a.mp4").string() + ": ffmpeg ", 0), 0u) << result.err;
  EXPECT_NE(result.err.find("Unknown encoder libx264"), std::string::npos) << result.err;
  EXPECT_TRUE(std::filesystem::is_empty(out.path()));
}

TEST(CliSequenceVideo, FramesOfAnotherSizeAreRefused) {
  if (!find_tool("ffmpeg")) GTEST_SKIP() << "ffmpeg is not installed";
  TemporaryDirectory in, out;
  write_file(in / "s_0.hdr", testing::grey_radiance(32, 20, 140, 128));
  write_file(in / "s_1.hdr", testing::grey_radiance(40, 30, 140, 128));
  const auto result = run_wardtone({"--sequence", (in / "s_%d.hdr").string(), "--video", (out / "a.mp4").string()});
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_EQ(result.err, "wardtone: error: " + (in / "s_1.hdr").string() +
                            ": is 40x30, the video's first frame 32x20: a video's frames share one size\n");
  EXPECT_TRUE(std::filesystem::is_empty(out.path()));
}

TEST(CliSequenceVideo, MistakesAreRefusedBeforeAnyWork) {
  TemporaryDirectory in, out;
  write_frames(in);
  const std::string pattern = (in / "v_%d.hdr").string();
  // No ffmpeg on PATH: named, and how to get it.
  auto missing = run_wardtone({"--sequence", pattern, "--video", (out / "a.mp4").string()}, "",
                              "export PATH=" + shell_quoted(out.path()));
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_EQ(missing.err,
            "wardtone: error: ffmpeg: not found on PATH: --video needs the ffmpeg program (Debian: apt-get install "
            "ffmpeg)\n");
  auto container = run_wardtone({"--sequence", pattern, "--video", (out / "a.avi").string()});
  EXPECT_EQ(container.exit_code, 2);
  EXPECT_NE(container.err.find("expected a .mp4, .m4v, .mov or .mkv file"), std::string::npos) << container.err;
  auto frames = run_wardtone({"--sequence", pattern, "-o", (out / "v_%d.exr").string(), "--video",
                              (out / "a.mp4").string()});
  EXPECT_EQ(frames.exit_code, 2);
  EXPECT_NE(frames.err.find("--video takes PNG frames"), std::string::npos) << frames.err;
  auto step = run_wardtone({"stats", (in / "v_0.hdr").string(), "-o", (out / "s.jsonl").string(), "--video",
                            (out / "a.mp4").string()});
  EXPECT_EQ(step.exit_code, 2);
  EXPECT_TRUE(std::filesystem::is_empty(out.path()));
}

}  // namespace
}  // namespace wardtone
