// SPDX-License-Identifier: MIT
// Sequences on the command line: --sequence on one machine, or its three
// steps (stats, plan, apply) as separate commands for a farm.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "wardtone/convert.hpp"
#include "wardtone/core/temporal_adaptation.hpp"
#include "wardtone/pipeline/sequence.hpp"

namespace wardtone::app {

enum class SequenceStep { whole, stats, plan, apply };

struct SequenceJob {
  SequenceStep step = SequenceStep::whole;
  ConvertRequest frame;                // the settings every frame takes; no input or output yet
  std::vector<std::string> inputs;     // frames (or statistics files for plan), in order
  std::vector<std::int64_t> numbers;   // each input's frame number (whole, stats; apply: the plan's)
  std::string output;                  // an output pattern (whole, apply) or the stats or plan file
  std::optional<std::string> plan_path;   // apply
  std::optional<std::string> report_path; // whole, apply: one JSON array, a record per frame
  TemporalSettings temporal;             // its fps is chosen when the frames are measured
  std::optional<double> fps;
  std::optional<GazeTrack> gaze;
  std::optional<std::string> video;
  std::optional<std::string> html_path;  // whole: the sequence's page (plot, filmstrip, table)      // --video: the frames as one video file, through ffmpeg         // --fixation-file: each frame's fixation points             // --fps; unset: the frames' own, else the default
  bool keep_going = false;
  bool quiet = false;
};

// The sequence options as given (empty: not given), checked and turned into
// a job; UsageError for what cannot be right.
struct SequenceOptions {
  std::string pattern;  // --sequence
  std::string frames, fps, temporal, adapt_rate, initial_adaptation, plan, fixation_file, video;
  bool keep_going = false;
};
SequenceJob make_sequence_job(SequenceStep step, const ConvertRequest& frame, const std::vector<std::string>& inputs,
                              const SequenceOptions& options, bool quiet);

int run_sequence(const SequenceJob& job);

}  // namespace wardtone::app
