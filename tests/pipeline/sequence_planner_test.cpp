// SPDX-License-Identifier: MIT
// The plan made one frame at a time, as --sequence makes it while it decodes
// each frame once, against the plan of the split steps made from them all.
#include <gtest/gtest.h>

#include <vector>

#include "wardtone/core/errors.hpp"
#include "wardtone/pipeline/sequence.hpp"

namespace wardtone {
namespace {

// Frames 10, 11, 13 (12 missing) of a light switched off and on again, rods
// too, the first carrying its own rate.
std::vector<FrameStatistics> switched_light() {
  return {{10, "f_0010.exr", 4, 3, 300.0, 120.0, 30.0},
          {11, "f_0011.exr", 4, 3, 2.0, 0.9, std::nullopt},
          {13, "f_0013.exr", 4, 3, 250.0, 100.0, 25.0}};
}

void expect_same_plans(const SequencePlan& a, const SequencePlan& b) {
  EXPECT_EQ(a.temporal.fps, b.temporal.fps);
  ASSERT_EQ(a.frames.size(), b.frames.size());
  for (std::size_t k = 0; k < a.frames.size(); ++k) {
    SCOPED_TRACE(k);
    EXPECT_EQ(a.frames[k].statistics.number, b.frames[k].statistics.number);
    EXPECT_EQ(a.frames[k].time, b.frames[k].time);
    EXPECT_EQ(a.frames[k].adapted.cones.adaptation, b.frames[k].adapted.cones.adaptation);
    EXPECT_EQ(a.frames[k].adapted.cones.unbleached, b.frames[k].adapted.cones.unbleached);
    ASSERT_TRUE(a.frames[k].adapted.rods && b.frames[k].adapted.rods);
    EXPECT_EQ(a.frames[k].adapted.rods->adaptation, b.frames[k].adapted.rods->adaptation);
    EXPECT_EQ(a.frames[k].adapted.cone_sensitivity, b.frames[k].adapted.cone_sensitivity);
    EXPECT_EQ(a.frames[k].adapted.rod_sensitivity, b.frames[k].adapted.rod_sensitivity);
  }
}

TEST(SequencePlanner, FrameByFrameIsTheModelOverTheFramesTimes) {
  for (TemporalModel model : {TemporalModel::pattanaik, TemporalModel::rate, TemporalModel::none}) {
    SCOPED_TRACE(to_string(model));
    TemporalSettings temporal;
    temporal.model = model;
    temporal.fps = 30.0;  // the first frame's own rate, which the planner picks
    // The targets by hand: frames 10, 11 and 13 at 0, 1/30 and 3/30 s.
    const std::vector<AdaptedFrame> expected =
        adapt_over_time({{0.0, 300.0, 120.0}, {1.0 / 30.0, 2.0, 0.9}, {3.0 / 30.0, 250.0, 100.0}}, temporal);
    SequencePlanner planner(temporal, std::nullopt);
    for (const FrameStatistics& frame : switched_light()) {
      const PlannedFrame placed = planner.add(frame);
      EXPECT_EQ(placed.statistics.number, frame.number);
    }
    const SequencePlan& plan = planner.plan();
    ASSERT_EQ(plan.frames.size(), 3u);
    for (std::size_t k = 0; k < 3; ++k) {
      SCOPED_TRACE(k);
      EXPECT_EQ(plan.frames[k].adapted.cones.adaptation, expected[k].cones.adaptation);
      EXPECT_EQ(plan.frames[k].adapted.cones.unbleached, expected[k].cones.unbleached);
      ASSERT_TRUE(plan.frames[k].adapted.rods && expected[k].rods);
      EXPECT_EQ(plan.frames[k].adapted.rods->adaptation, expected[k].rods->adaptation);
      EXPECT_EQ(plan.frames[k].adapted.cone_sensitivity, expected[k].cone_sensitivity);
    }
    // The split steps' plan, from the statistics in any order, is the same.
    std::vector<FrameStatistics> shuffled = switched_light();
    std::swap(shuffled[0], shuffled[2]);
    expect_same_plans(plan_sequence(shuffled, temporal), plan);
  }
}

TEST(SequencePlanner, TheFirstFramesRateUnlessOneIsGiven) {
  SequencePlanner own({}, std::nullopt);
  own.add(switched_light()[0]);
  EXPECT_EQ(own.plan().temporal.fps, 30.0);
  // Frame 11 is 1/30 s after frame 10, frame 13 a gap of 3/30 s.
  own.add(switched_light()[1]);
  own.add(switched_light()[2]);
  EXPECT_DOUBLE_EQ(own.plan().frames[2].time, 0.1);
  SequencePlanner given({}, 10.0);
  given.add(switched_light()[0]);
  given.add(switched_light()[1]);
  EXPECT_EQ(given.plan().temporal.fps, 10.0);
  EXPECT_DOUBLE_EQ(given.plan().frames[1].time, 0.1);
  // Without a rate anywhere, the default.
  SequencePlanner plain({}, std::nullopt);
  plain.add(switched_light()[1]);
  EXPECT_EQ(plain.plan().temporal.fps, TemporalSettings{}.fps);
  EXPECT_THROW(SequencePlanner({}, -1.0).add(switched_light()[0]), UsageError);
}

}  // namespace
}  // namespace wardtone
