// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// The eye's adaptation over time, for sequences of frames: how far the
/// viewer has adapted to each frame's target (the world adaptation its
/// statistic gives alone), and how that changes Ward's factor. The two
/// models of docs/METHOD.md §8; pure functions of the frame targets and the
/// times between them, so a plan made on one machine maps frames anywhere.
#include <optional>
#include <string_view>
#include <vector>

namespace wardtone {

enum class TemporalModel {
  none,       ///< each frame adapted to its own target at once
  pattanaik,  ///< neural adaptation and pigment bleaching (Pattanaik et al. 2000)
  rate,       ///< log2 adaptation moving at most so many stops a second
};

std::string_view to_string(TemporalModel model);
/// "none", "pattanaik" or "rate"; nullopt for anything else.
std::optional<TemporalModel> temporal_model_from(std::string_view name);

/// One kind of photoreceptor in Pattanaik et al.'s model, with the constants
/// that pfstools' pfstmo_pattanaik00 uses (docs/METHOD.md §8).
struct PhotoreceptorConstants {
  double neural_time = 0.0;     ///< t0, s: the neural adaptation's time constant
  double bleach_recovery = 0.0; ///< tau, s: pigment regeneration
  double bleach_rate = 0.0;     ///< K, cd/m²·s: the luminance that bleaches at rate 1/s per unit
};
inline constexpr PhotoreceptorConstants cone_constants{0.080, 110.0, 2.2e8};
inline constexpr PhotoreceptorConstants rod_constants{0.150, 400.0, 16.0};

/// Where one kind of photoreceptor stands.
struct PhotoreceptorState {
  double adaptation = 0.0;  ///< A, cd/m² (scotopic cd/m² for rods)
  double unbleached = 1.0;  ///< B in (0, 1]: the fraction of pigment left
};

/// B at steady state under luminance `luminance`: 1 / (1 + G tau / K).
double steady_unbleached(double luminance, const PhotoreceptorConstants& constants);
/// Adapted to `luminance` for ever: A = G, B = its steady state.
PhotoreceptorState steady_state(double luminance, const PhotoreceptorConstants& constants);
/// The exact solution over `seconds` of constant target `luminance`:
/// A <- G + (A - G) e^(-dt / t0); B <- B_inf + (B - B_inf) e^(-(1/tau + G/K) dt).
/// Unlike an explicit Euler step, it can neither overshoot nor go negative.
PhotoreceptorState pattanaik_step(const PhotoreceptorState& state, double luminance, double seconds,
                                  const PhotoreceptorConstants& constants);
/// The factor on Ward's m for this state: B / B_inf(A). Bleached pigment
/// (after bright light) makes it below 1, the display darker than steady
/// state; after darkness it is above 1.
double sensitivity(const PhotoreceptorState& state, const PhotoreceptorConstants& constants);

/// Model B: log2 of `adaptation` moves toward log2 `target` by at most
/// `up` stops a second when brightening and `down` when darkening.
double rate_step(double adaptation, double target, double seconds, double up, double down);

/// What the user chose for a sequence. Defaults are written once, here.
struct TemporalSettings {
  TemporalModel model = TemporalModel::pattanaik;
  double fps = 24.0;  ///< frames a second, when the frames do not say
  /// Stops a second for `rate`: brightening and darkening. 3 and 1 are the
  /// speed-up and speed-down defaults of Unreal Engine's eye adaptation,
  /// the engineering model's best-known user.
  double rate_up = 3.0;
  double rate_down = 1.0;
  /// A starting adaptation, cd/m², for cones (and rods in proportion);
  /// unset: adapted to the first frame.
  std::optional<double> initial_adaptation;
};

/// A frame's target: what its statistic gives for the frame alone.
struct FrameTarget {
  double time = 0.0;                   ///< seconds since the first frame
  double cones = 0.0;                  ///< photopic world adaptation, cd/m²
  std::optional<double> rods;          ///< scotopic, for operators with a rod term
};

/// Where the eye stands at a frame, and what it does to Ward's factor.
struct AdaptedFrame {
  PhotoreceptorState cones;
  std::optional<PhotoreceptorState> rods;
  double cone_sensitivity = 1.0;  ///< multiplies the colour term's m
  double rod_sensitivity = 1.0;   ///< multiplies the rod term
};

/// The model run one frame at a time, in order of time: what
/// adapt_over_time does, for a caller that learns the targets one by one (a
/// sequence mapped as its frames are decoded).
class TemporalAdaptation {
 public:
  explicit TemporalAdaptation(const TemporalSettings& settings);
  /// The next frame's state. Throws std::invalid_argument as adapt_over_time.
  AdaptedFrame next(const FrameTarget& target);

 private:
  TemporalSettings settings_;
  std::size_t frames_ = 0;
  double previous_time_ = 0.0;
  AdaptedFrame previous_;
};

/// The plan: the model run over the targets in order of time. Frames need
/// not be evenly spaced (a gap left by a missing frame keeps its time).
/// Throws std::invalid_argument for targets that are not finite and
/// non-negative, or times that do not increase.
std::vector<AdaptedFrame> adapt_over_time(const std::vector<FrameTarget>& targets, const TemporalSettings& settings);

}  // namespace wardtone
