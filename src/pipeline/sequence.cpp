// SPDX-License-Identifier: MIT
#include "wardtone/pipeline/sequence.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>

#include "wardtone/core/errors.hpp"
#include "wardtone/core/text.hpp"
#include "wardtone/formats/format_table.hpp"
#include "wardtone/io/input_file.hpp"
#include "wardtone/pipeline/tone_map.hpp"

namespace wardtone {
namespace {

std::int64_t whole_number(std::string_view text, std::string_view what) {
  std::int64_t value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size() || text.empty())
    throw UsageError("", fmt::format("--frames: '{}' is not a whole number ({})", terminal_text(text), what));
  return value;
}

nlohmann::json state_json(const PhotoreceptorState& state) {
  return {{"adaptation", state.adaptation}, {"unbleached", state.unbleached}};
}

PhotoreceptorState state_from(const nlohmann::json& json) {
  return {json.at("adaptation").get<double>(), json.at("unbleached").get<double>()};
}

nlohmann::json statistics_json(const FrameStatistics& s) {
  nlohmann::json json{{"frame", s.number}, {"input", valid_utf8(s.input)}, {"width", s.width},
                      {"height", s.height}, {"target", s.cones}};
  if (s.rods) json["target_rods"] = *s.rods;
  if (s.frames_per_second) json["fps"] = *s.frames_per_second;
  return json;
}

FrameStatistics statistics_from(const nlohmann::json& json) {
  FrameStatistics s;
  s.number = json.at("frame").get<std::int64_t>();
  s.input = json.at("input").get<std::string>();
  s.width = json.at("width").get<std::int64_t>();
  s.height = json.at("height").get<std::int64_t>();
  s.cones = json.at("target").get<double>();
  if (json.contains("target_rods")) s.rods = json.at("target_rods").get<double>();
  if (json.contains("fps")) s.frames_per_second = json.at("fps").get<double>();
  return s;
}

}  // namespace

FrameRange frame_range_from(std::string_view text) {
  FrameRange range;
  std::string_view span = text;
  if (const auto colon = text.find(':'); colon != std::string_view::npos) {
    range.step = whole_number(text.substr(colon + 1), "the step");
    span = text.substr(0, colon);
  }
  // The first number may be negative; the dash that separates is after it.
  const auto dash = span.find('-', 1);
  if (dash == std::string_view::npos)
    throw UsageError("", fmt::format("--frames: expected A-B or A-B:STEP, not '{}'", terminal_text(text)));
  range.first = whole_number(span.substr(0, dash), "the first frame");
  range.last = whole_number(span.substr(dash + 1), "the last frame");
  if (range.step < 1) throw UsageError("", "--frames: the step must be at least 1");
  if (range.last < range.first) throw UsageError("", "--frames: the last frame comes before the first");
  if ((range.last - range.first) / range.step >= 1'000'000)
    throw UsageError("", "--frames: more than a million frames");
  return range;
}

std::vector<std::int64_t> frame_numbers(const FrameRange& range) {
  std::vector<std::int64_t> numbers;
  for (std::int64_t number = range.first; number <= range.last; number += range.step) numbers.push_back(number);
  return numbers;
}

std::string frame_name(std::string_view pattern, std::int64_t number, std::string_view option) {
  std::string name;
  int conversions = 0;
  for (std::size_t i = 0; i < pattern.size(); ++i) {
    if (pattern[i] != '%') {
      name += pattern[i];
      continue;
    }
    if (i + 1 < pattern.size() && pattern[i + 1] == '%') {
      name += '%';
      ++i;
      continue;
    }
    // %[0][width]d, as printf and every renderer's frame names have it.
    std::size_t j = i + 1;
    const bool zero = j < pattern.size() && pattern[j] == '0';
    if (zero) ++j;
    int width = 0;
    while (j < pattern.size() && pattern[j] >= '0' && pattern[j] <= '9' && width < 100)
      width = width * 10 + (pattern[j++] - '0');
    if (j >= pattern.size() || pattern[j] != 'd')
      throw UsageError("", fmt::format("{}: '{}' holds a % that is not %d, %4d or %04d (write %% for a percent sign)",
                                       option, terminal_text(pattern)));
    name += zero ? fmt::format("{:0{}}", number, width) : fmt::format("{:{}}", number, width);
    ++conversions;
    i = j;
  }
  if (conversions != 1)
    throw UsageError("", fmt::format("{}: '{}' needs exactly one frame number conversion such as %04d", option,
                                     terminal_text(pattern)));
  return name;
}

GazeTrack read_gaze_track(const std::string& text, const std::string& subject) {
  GazeTrack track;
  std::istringstream lines(text);
  std::string line;
  for (int line_number = 1; std::getline(lines, line); ++line_number) {
    line = line.substr(0, line.find('#'));
    std::istringstream fields(line);
    std::string frame_text, x_text, y_text, extra;
    if (!(fields >> frame_text)) continue;
    const auto refuse = [&](std::string_view why) {
      throw CorruptInput(subject, fmt::format("line {}: {} (expected FRAME X Y, X and Y in pixels)", line_number, why));
    };
    if (!(fields >> x_text >> y_text) || (fields >> extra)) refuse("not three fields");
    std::int64_t frame = 0;
    double x = 0.0, y = 0.0;
    const auto whole = [](const std::string& field, auto& value) {
      const auto [end, error] = std::from_chars(field.data(), field.data() + field.size(), value);
      return error == std::errc() && end == field.data() + field.size();
    };
    if (!whole(frame_text, frame)) refuse(fmt::format("'{}' is not a frame number", terminal_text(frame_text)));
    if (!whole(x_text, x) || !whole(y_text, y) || !std::isfinite(x) || !std::isfinite(y))
      refuse("the point is not two numbers");
    // As --fixation: pixel centres are whole numbers, so a point lies at
    // -0.5 or more; analyse checks the far edges against the frame's size.
    if (x < -0.5 || y < -0.5) refuse(fmt::format("{} {} lies off the picture", x, y));
    std::vector<FixationPoint>& points = track[frame];
    if (points.size() == max_fixation_points)
      refuse(fmt::format("frame {} has more than {} points", frame, max_fixation_points));
    points.push_back({x, y});
  }
  if (track.empty()) throw CorruptInput(subject, "holds no gaze point (lines FRAME X Y)");
  return track;
}

std::vector<FixationPoint> gaze_at(const GazeTrack& track, std::int64_t number) {
  auto after = track.upper_bound(number);
  if (after == track.begin()) return {};
  return std::prev(after)->second;
}

FrameStatistics frame_statistics(const Mapping& measured, std::int64_t number, const std::string& input) {
  return {number,      input, measured.info.width, measured.info.height, measured.lwa, measured.lwa_scotopic,
          measured.info.frames_per_second};
}

FrameStatistics measure_frame(const std::string& input, std::int64_t number, const ConvertRequest& request) {
  try {
    // The statistics alone: the output's format, which may change the
    // display encoding, cannot change the adaptation.
    std::unique_ptr<ImageReader> reader = open_image(InputFile::open(input), request.reader);
    return frame_statistics(analyse(*reader, request.settings), number, input);
  } catch (Error& error) {
    if (error.subject().empty()) error.set_subject(input);
    throw;
  }
}

std::string statistics_line(const FrameStatistics& statistics) { return statistics_json(statistics).dump() + "\n"; }

std::vector<FrameStatistics> read_statistics(const std::string& text, const std::string& subject) {
  std::vector<FrameStatistics> all;
  std::istringstream lines(text);
  std::string line;
  for (int number = 1; std::getline(lines, line); ++number) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    try {
      all.push_back(statistics_from(nlohmann::json::parse(line)));
    } catch (const nlohmann::json::exception& error) {
      throw CorruptInput(subject, fmt::format("line {}: not a frame's statistics ({})", number, error.what()));
    }
  }
  if (all.empty()) throw CorruptInput(subject, "holds no frame statistics");
  return all;
}

double sequence_fps(std::optional<double> given, const std::vector<FrameStatistics>& statistics) {
  if (given) return *given;
  const auto earliest = std::ranges::min_element(statistics, {}, &FrameStatistics::number);
  if (earliest != statistics.end() && earliest->frames_per_second) return *earliest->frames_per_second;
  return TemporalSettings{}.fps;
}

SequencePlanner::SequencePlanner(const TemporalSettings& temporal, std::optional<double> fps)
    : fps_(fps), plan_{temporal, {}} {}

PlannedFrame SequencePlanner::add(FrameStatistics statistics) {
  if (!model_) {
    plan_.temporal.fps = sequence_fps(fps_, {statistics});
    const double fps = plan_.temporal.fps;
    if (!(fps > 0.0) || !std::isfinite(fps)) throw UsageError("", "--fps must be positive");
    model_.emplace(plan_.temporal);
  }
  const FrameTarget target{
      plan_.frames.empty()
          ? 0.0
          : static_cast<double>(statistics.number - plan_.frames.front().statistics.number) / plan_.temporal.fps,
      statistics.cones, statistics.rods};
  const AdaptedFrame adapted = model_->next(target);
  plan_.frames.push_back({std::move(statistics), target.time, adapted});
  return plan_.frames.back();
}

SequencePlan plan_sequence(std::vector<FrameStatistics> statistics, const TemporalSettings& temporal) {
  if (statistics.empty()) throw UsageError("", "a sequence needs at least one frame");
  std::ranges::sort(statistics, {}, &FrameStatistics::number);
  for (std::size_t k = 1; k < statistics.size(); ++k)
    if (statistics[k].number == statistics[k - 1].number)
      throw UsageError("", fmt::format("frame {} appears twice ({} and {})", statistics[k].number,
                                       terminal_text(statistics[k - 1].input), terminal_text(statistics[k].input)));
  SequencePlanner planner(temporal, temporal.fps);
  for (FrameStatistics& frame : statistics) planner.add(std::move(frame));
  return planner.plan();
}

std::string plan_json(const SequencePlan& plan) {
  nlohmann::json frames = nlohmann::json::array();
  for (const PlannedFrame& frame : plan.frames) {
    nlohmann::json json = statistics_json(frame.statistics);
    json["time"] = frame.time;
    json["cones"] = state_json(frame.adapted.cones);
    if (frame.adapted.rods) json["rods"] = state_json(*frame.adapted.rods);
    json["cone_sensitivity"] = frame.adapted.cone_sensitivity;
    json["rod_sensitivity"] = frame.adapted.rod_sensitivity;
    frames.push_back(std::move(json));
  }
  const TemporalSettings& t = plan.temporal;
  nlohmann::json json{{"temporal", to_string(t.model)}, {"fps", t.fps}, {"rate_up", t.rate_up},
                      {"rate_down", t.rate_down}, {"frames", std::move(frames)}};
  if (t.initial_adaptation) json["initial_adaptation"] = *t.initial_adaptation;
  return json.dump(1) + "\n";
}

SequencePlan read_plan(const std::string& text, const std::string& subject) {
  try {
    const nlohmann::json json = nlohmann::json::parse(text);
    SequencePlan plan;
    const auto model = temporal_model_from(json.at("temporal").get<std::string>());
    if (!model) throw CorruptInput(subject, "names no temporal model wardtone knows");
    plan.temporal.model = *model;
    plan.temporal.fps = json.at("fps").get<double>();
    plan.temporal.rate_up = json.at("rate_up").get<double>();
    plan.temporal.rate_down = json.at("rate_down").get<double>();
    if (json.contains("initial_adaptation")) plan.temporal.initial_adaptation = json.at("initial_adaptation").get<double>();
    for (const nlohmann::json& frame : json.at("frames")) {
      PlannedFrame planned{statistics_from(frame), frame.at("time").get<double>(), {}};
      planned.adapted.cones = state_from(frame.at("cones"));
      if (frame.contains("rods")) planned.adapted.rods = state_from(frame.at("rods"));
      planned.adapted.cone_sensitivity = frame.at("cone_sensitivity").get<double>();
      planned.adapted.rod_sensitivity = frame.at("rod_sensitivity").get<double>();
      plan.frames.push_back(std::move(planned));
    }
    return plan;
  } catch (const nlohmann::json::exception& error) {
    throw CorruptInput(subject, fmt::format("not a sequence plan ({})", error.what()));
  }
}

const PlannedFrame* find_frame(const SequencePlan& plan, std::string_view input) {
  for (const PlannedFrame& frame : plan.frames)
    if (frame.statistics.input == input) return &frame;
  return nullptr;
}

Mapping adapted_mapping(const Mapping& measured, const AdaptedFrame& adapted) {
  Mapping shown = measured.with_adaptation(adapted.cones.adaptation,
                                           adapted.rods ? std::optional(adapted.rods->adaptation) : std::nullopt);
  // The frame's own target, where the eye has not reached it: a frame
  // adapted to itself (temporal model none, the first frame) is the picture
  // a run of its own gives, metadata and all.
  if (shown.lwa != measured.lwa) shown.factors.emplace_back("target_lwa", measured.lwa);
  if (measured.lwa_scotopic && shown.lwa_scotopic != measured.lwa_scotopic)
    shown.factors.emplace_back("target_lwa_scotopic", *measured.lwa_scotopic);
  if (adapted.cone_sensitivity != 1.0 || adapted.rod_sensitivity != 1.0) {
    // Bleached pigment scales each term's m (docs/METHOD.md §8).
    shown.m *= adapted.cone_sensitivity;
    shown.n = shown.m / shown.ldmax;
    shown.to_display = display_matrix(shown.info, shown.n);
    if (shown.scotopic) shown.scotopic->scale *= adapted.rod_sensitivity;
    shown.factors.emplace_back("cone_sensitivity", adapted.cone_sensitivity);
    if (adapted.rods) shown.factors.emplace_back("rod_sensitivity", adapted.rod_sensitivity);
  }
  return shown;
}

}  // namespace wardtone
