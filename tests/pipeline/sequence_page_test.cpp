// SPDX-License-Identifier: MIT
// The sequence page's plot and filmstrip: which frames get a thumbnail, and
// where the plot puts each frame's target and adapted state.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "wardtone/pipeline/sequence_page.hpp"

namespace wardtone {
namespace {

TEST(SequencePage, TheFilmstripSpreadsItsFramesEvenly) {
  EXPECT_EQ(filmstrip_indices(3), (std::vector<std::size_t>{0, 1, 2}));
  const auto many = filmstrip_indices(1000);
  ASSERT_EQ(many.size(), filmstrip_frames);
  EXPECT_EQ(many.front(), 0u);
  EXPECT_EQ(many.back(), 999u);
  for (std::size_t i = 1; i < many.size(); ++i) {
    const double gap = static_cast<double>(many[i] - many[i - 1]);
    EXPECT_NEAR(gap, 999.0 / 47.0, 1.0) << i;
  }
}

// The points of the polyline of class `name`, as (x, y) pairs.
std::vector<std::pair<double, double>> points(const std::string& svg, const std::string& name) {
  const std::string start = "<polyline class=\"" + name + "\" points=\"";
  const std::size_t begin = svg.find(start);
  EXPECT_NE(begin, std::string::npos) << name;
  if (begin == std::string::npos) return {};
  std::istringstream text(svg.substr(begin + start.size(), svg.find('"', begin + start.size()) - begin - start.size()));
  std::vector<std::pair<double, double>> all;
  double x = 0.0, y = 0.0;
  char comma = 0;
  while (text >> x >> comma >> y) all.emplace_back(x, y);
  return all;
}

TEST(SequencePage, ThePlotPutsEachFrameAtItsTimeAndLuminance) {
  std::vector<SequencePageFrame> frames;
  // Targets 1000, 10, 10, 10 cd/m²; the adapted state between them.
  for (int k = 0; k < 4; ++k) {
    SequencePageFrame frame;
    frame.number = k;
    frame.time = 0.5 * k;
    frame.target = k == 0 ? 1000.0 : 10.0;
    frame.adapted = k == 0 ? 1000.0 : 1000.0 / std::pow(10.0, k * 0.5);
    frame.n = 1e-3 * k + 1e-3;
    frames.push_back(frame);
  }
  const std::string svg = sequence_plot_svg(frames);
  const auto target = points(svg, "target"), adapted = points(svg, "adapted"), n = points(svg, "n");
  ASSERT_EQ(target.size(), 4u);
  ASSERT_EQ(adapted.size(), 4u);
  ASSERT_EQ(n.size(), 4u);
  // x is linear in time; y is linear in log10 luminance, down for brighter.
  for (int k = 1; k < 4; ++k) {
    EXPECT_NEAR(target[k].first - target[0].first, k * (target[1].first - target[0].first), 0.02);
    EXPECT_DOUBLE_EQ(adapted[k].first, target[k].first);
  }
  const double per_decade = (target[1].second - target[0].second) / 2.0;  // 1000 -> 10: two decades
  EXPECT_GT(per_decade, 0.0);
  EXPECT_NEAR(adapted[1].second - adapted[0].second, 0.5 * per_decade, 0.02);
  EXPECT_NEAR(adapted[3].second - adapted[0].second, 1.5 * per_decade, 0.02);
  EXPECT_DOUBLE_EQ(target[2].second, target[1].second);
  // The n panel lies below the luminance panel, n rising upward.
  EXPECT_GT(n[0].second, target[1].second);
  EXPECT_LT(n[3].second, n[0].second);
}

}  // namespace
}  // namespace wardtone
