// SPDX-License-Identifier: MIT
#include "wardtone/core/temporal_adaptation.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace wardtone {
namespace {

// log2 of a zero target is -inf: the rate model floors targets where the
// log-mean statistic floors luminance.
constexpr double rate_floor = 1e-6;

void check_target(double value, std::size_t frame, const char* what) {
  if (!std::isfinite(value) || value < 0.0)
    throw std::invalid_argument("frame " + std::to_string(frame) + ": the " + what +
                                " target is not a finite, non-negative luminance");
}

}  // namespace

std::string_view to_string(TemporalModel model) {
  switch (model) {
    case TemporalModel::none: return "none";
    case TemporalModel::pattanaik: return "pattanaik";
    case TemporalModel::rate: return "rate";
  }
  return "none";
}

std::optional<TemporalModel> temporal_model_from(std::string_view name) {
  for (TemporalModel model : {TemporalModel::none, TemporalModel::pattanaik, TemporalModel::rate})
    if (name == to_string(model)) return model;
  return std::nullopt;
}

double steady_unbleached(double luminance, const PhotoreceptorConstants& constants) {
  return 1.0 / (1.0 + luminance * constants.bleach_recovery / constants.bleach_rate);
}

PhotoreceptorState steady_state(double luminance, const PhotoreceptorConstants& constants) {
  return {luminance, steady_unbleached(luminance, constants)};
}

PhotoreceptorState pattanaik_step(const PhotoreceptorState& state, double luminance, double seconds,
                                  const PhotoreceptorConstants& constants) {
  PhotoreceptorState next;
  next.adaptation = luminance + (state.adaptation - luminance) * std::exp(-seconds / constants.neural_time);
  const double steady = steady_unbleached(luminance, constants);
  const double rate = 1.0 / constants.bleach_recovery + luminance / constants.bleach_rate;
  next.unbleached = steady + (state.unbleached - steady) * std::exp(-rate * seconds);
  return next;
}

double sensitivity(const PhotoreceptorState& state, const PhotoreceptorConstants& constants) {
  return state.unbleached / steady_unbleached(state.adaptation, constants);
}

double rate_step(double adaptation, double target, double seconds, double up, double down) {
  const double from = std::log2(std::max(adaptation, rate_floor));
  const double to = std::log2(std::max(target, rate_floor));
  const double moved = to > from ? std::min(to, from + up * seconds) : std::max(to, from - down * seconds);
  return std::exp2(moved);
}

TemporalAdaptation::TemporalAdaptation(const TemporalSettings& settings) : settings_(settings) {}

AdaptedFrame TemporalAdaptation::next(const FrameTarget& target) {
  const std::size_t k = frames_;
  check_target(target.cones, k, "cones'");
  if (target.rods) check_target(*target.rods, k, "rods'");
  if (k > 0 && !(target.time > previous_time_))
    throw std::invalid_argument("frame " + std::to_string(k) + ": its time does not follow the frame before");
  ++frames_;

  AdaptedFrame frame;
  if (k == 0) {
    // The viewer arrives adapted: to the first frame, or to the level given
    // (rods in the first frame's proportion of scotopic to photopic).
    const double cones = settings_.initial_adaptation.value_or(target.cones);
    frame.cones = steady_state(cones, cone_constants);
    if (target.rods) {
      const double ratio = target.cones > 0.0 ? *target.rods / target.cones : 1.0;
      frame.rods = steady_state(settings_.initial_adaptation ? cones * ratio : *target.rods, rod_constants);
    }
    if (settings_.model == TemporalModel::none) {
      frame.cones = steady_state(target.cones, cone_constants);
      if (target.rods) frame.rods = steady_state(*target.rods, rod_constants);
    }
  } else {
    // Frame k is seen for the interval before it (as pfstools' model does:
    // the eye adapts to what it is looking at now).
    const AdaptedFrame& before = previous_;
    const double seconds = target.time - previous_time_;
    switch (settings_.model) {
      case TemporalModel::none:
        frame.cones = steady_state(target.cones, cone_constants);
        if (target.rods) frame.rods = steady_state(*target.rods, rod_constants);
        break;
      case TemporalModel::pattanaik:
        frame.cones = pattanaik_step(before.cones, target.cones, seconds, cone_constants);
        if (target.rods)
          frame.rods = pattanaik_step(before.rods.value_or(steady_state(*target.rods, rod_constants)), *target.rods,
                                      seconds, rod_constants);
        break;
      case TemporalModel::rate:
        frame.cones = {rate_step(before.cones.adaptation, target.cones, seconds, settings_.rate_up, settings_.rate_down),
                       1.0};
        if (target.rods) {
          const double rods_before = before.rods ? before.rods->adaptation : *target.rods;
          frame.rods = PhotoreceptorState{
              rate_step(rods_before, *target.rods, seconds, settings_.rate_up, settings_.rate_down), 1.0};
        }
        break;
    }
  }
  // Only the bleaching model changes sensitivity; the others keep Ward's m.
  if (settings_.model == TemporalModel::pattanaik) {
    frame.cone_sensitivity = sensitivity(frame.cones, cone_constants);
    if (frame.rods) frame.rod_sensitivity = sensitivity(*frame.rods, rod_constants);
  } else {
    frame.cones.unbleached = steady_unbleached(frame.cones.adaptation, cone_constants);
    if (frame.rods) frame.rods->unbleached = steady_unbleached(frame.rods->adaptation, rod_constants);
  }
  previous_ = frame;
  previous_time_ = target.time;
  return frame;
}

std::vector<AdaptedFrame> adapt_over_time(const std::vector<FrameTarget>& targets, const TemporalSettings& settings) {
  TemporalAdaptation model(settings);
  std::vector<AdaptedFrame> frames;
  frames.reserve(targets.size());
  for (const FrameTarget& target : targets) frames.push_back(model.next(target));
  return frames;
}

}  // namespace wardtone
