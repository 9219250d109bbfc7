// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// Sequences of frames with the eye's adaptation over time, in three steps
/// whose composition is exactly the single-machine run, so that a render
/// farm can spread them: statistics per frame (any order, anywhere), one
/// small sequential plan (the temporal model over the frames' targets), and
/// the mapping of each frame from the plan (any order, anywhere).
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "wardtone/convert.hpp"
#include "wardtone/core/fovea.hpp"
#include "wardtone/core/temporal_adaptation.hpp"
#include "wardtone/pipeline/mapping.hpp"

namespace wardtone {

/// Frame numbers A-B[:STEP], inclusive.
struct FrameRange {
  std::int64_t first = 0;
  std::int64_t last = 0;
  std::int64_t step = 1;
};
/// Parses "A-B" or "A-B:STEP"; UsageError naming --frames otherwise.
FrameRange frame_range_from(std::string_view text);
std::vector<std::int64_t> frame_numbers(const FrameRange& range);

/// `pattern` with its one printf integer conversion (%d, %4d, %04d) replaced
/// by `number`; "%%" is a percent sign. UsageError naming `option` for a
/// pattern without exactly one conversion.
std::string frame_name(std::string_view pattern, std::int64_t number, std::string_view option);

/// Where the viewer looks in each frame (--fixation-file): a gaze track.
using GazeTrack = std::map<std::int64_t, std::vector<FixationPoint>>;
/// Lines "FRAME X Y", X and Y in pixels as --fixation takes them; several
/// lines of one frame give it several points; '#' starts a comment.
/// CorruptInput naming `subject` and the line.
GazeTrack read_gaze_track(const std::string& text, const std::string& subject);
/// Frame `number`'s points: its own lines, else those of the latest frame
/// before it (a track sampled more sparsely than the frames holds its gaze),
/// else none: the frame adapts to the whole picture (or --region).
std::vector<FixationPoint> gaze_at(const GazeTrack& track, std::int64_t number);

/// What the statistics step measures of one frame: its target.
struct FrameStatistics {
  std::int64_t number = 0;  ///< the frame's number: its place in time
  std::string input;
  std::int64_t width = 0, height = 0;
  double cones = 0.0;          ///< the --adapt statistic of the frame alone, cd/m²
  std::optional<double> rods;  ///< scotopic, for operators with a rod term
  std::optional<double> frames_per_second;  ///< the file's own rate (OpenEXR's framesPerSecond)
};

/// Reads the frame and measures it with `request`'s settings (its input and
/// outputs are ignored). Errors name the frame's file.
FrameStatistics measure_frame(const std::string& input, std::int64_t number, const ConvertRequest& request);
/// What the statistics step keeps of a frame's measured mapping.
FrameStatistics frame_statistics(const Mapping& measured, std::int64_t number, const std::string& input);
/// One JSON object on one line; lines of any order concatenate into a
/// statistics file.
std::string statistics_line(const FrameStatistics& statistics);
/// Every line of a statistics file; IoError/CorruptInput naming `subject`.
std::vector<FrameStatistics> read_statistics(const std::string& text, const std::string& subject);

/// The sequence's rate: `given` (--fps), else the earliest frame's own
/// (OpenEXR's framesPerSecond), else TemporalSettings' default.
double sequence_fps(std::optional<double> given, const std::vector<FrameStatistics>& statistics);

/// One frame of a plan.
struct PlannedFrame {
  FrameStatistics statistics;
  double time = 0.0;  ///< seconds after the first frame
  AdaptedFrame adapted;
};

struct SequencePlan {
  TemporalSettings temporal;
  std::vector<PlannedFrame> frames;  ///< in order of frame number
};

/// The temporal model over the frames, ordered by number (any order in,
/// duplicates refused); frame k is at (number_k - number_0) / fps seconds,
/// so a missing frame leaves its gap in time.
SequencePlan plan_sequence(std::vector<FrameStatistics> statistics, const TemporalSettings& temporal);
/// plan_sequence one frame at a time, for frames that arrive in order of
/// number (a sequence mapped as its frames are decoded): the same plan.
class SequencePlanner {
 public:
  /// `fps` unset: the first frame's own rate, else the default (sequence_fps).
  SequencePlanner(const TemporalSettings& temporal, std::optional<double> fps);
  /// The next frame, numbered after the one before; its place in the plan.
  /// UsageError for a rate that is not positive; std::invalid_argument as
  /// adapt_over_time.
  PlannedFrame add(FrameStatistics statistics);
  /// The frames so far; temporal.fps is the chosen rate once one was added.
  const SequencePlan& plan() const { return plan_; }

 private:
  std::optional<double> fps_;
  SequencePlan plan_;
  std::optional<TemporalAdaptation> model_;
};

/// The plan as JSON, doubles written so that they read back exactly.
std::string plan_json(const SequencePlan& plan);
SequencePlan read_plan(const std::string& text, const std::string& subject);
/// The planned frame for `input`, or nullptr.
const PlannedFrame* find_frame(const SequencePlan& plan, std::string_view input);

/// The mapping a frame is shown with: its own measured mapping moved to the
/// adapted state (Lwa = the cones' adaptation, the rods' likewise), with
/// the bleaching model's sensitivity on each term. The report lists the
/// frame's target and the state under "method_factors".
Mapping adapted_mapping(const Mapping& measured, const AdaptedFrame& adapted);

}  // namespace wardtone
