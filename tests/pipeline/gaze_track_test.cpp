// SPDX-License-Identifier: MIT
// The gaze track of --fixation-file: its lines, and which points each frame
// takes when the track is sampled more sparsely than the frames.
#include <gtest/gtest.h>

#include <string>

#include "wardtone/core/errors.hpp"
#include "wardtone/pipeline/sequence.hpp"

namespace wardtone {
namespace {

TEST(GazeTrack, LinesGivePointsPerFrame) {
  const GazeTrack track = read_gaze_track("# frame x y\n10 4 2.5\n10 7 1   # a second point\n\n12 -0.5 0\n", "gaze");
  ASSERT_EQ(track.size(), 2u);
  ASSERT_EQ(track.at(10).size(), 2u);
  EXPECT_DOUBLE_EQ(track.at(10)[0].x, 4.0);
  EXPECT_DOUBLE_EQ(track.at(10)[0].y, 2.5);
  EXPECT_DOUBLE_EQ(track.at(10)[1].x, 7.0);
  EXPECT_DOUBLE_EQ(track.at(12)[0].x, -0.5);
}

TEST(GazeTrack, AFrameWithoutLinesHoldsTheLatestGazeBeforeIt) {
  const GazeTrack track = read_gaze_track("10 4 2\n12 6 3\n", "gaze");
  EXPECT_TRUE(gaze_at(track, 9).empty());  // before the track: the whole picture
  EXPECT_DOUBLE_EQ(gaze_at(track, 10).at(0).x, 4.0);
  EXPECT_DOUBLE_EQ(gaze_at(track, 11).at(0).x, 4.0);
  EXPECT_DOUBLE_EQ(gaze_at(track, 12).at(0).x, 6.0);
  EXPECT_DOUBLE_EQ(gaze_at(track, 400).at(0).y, 3.0);
}

TEST(GazeTrack, BrokenLinesAreNamed) {
  const auto message = [](const std::string& text) {
    try {
      read_gaze_track(text, "gaze.txt");
    } catch (const CorruptInput& error) {
      EXPECT_EQ(error.subject(), "gaze.txt");
      return error.message();
    }
    return std::string("accepted");
  };
  EXPECT_NE(message("1 2 3\n4 5\n").find("line 2: not three fields"), std::string::npos);
  EXPECT_NE(message("1 2 3 4\n").find("line 1: not three fields"), std::string::npos);
  EXPECT_NE(message("x 2 3\n").find("'x' is not a frame number"), std::string::npos);
  EXPECT_NE(message("1 2 nan\n").find("not two numbers"), std::string::npos);
  EXPECT_NE(message("1 -1 3\n").find("lies off the picture"), std::string::npos);
  EXPECT_NE(message("# nothing\n").find("holds no gaze point"), std::string::npos);
  std::string many;
  for (std::size_t k = 0; k <= max_fixation_points; ++k) many += "3 1 1\n";
  EXPECT_NE(message(many).find("frame 3 has more than"), std::string::npos);
}

}  // namespace
}  // namespace wardtone
