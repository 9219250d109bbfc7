// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// The settings as text, the way the command line (and any other front end
/// that takes the same names: Python, a configuration file) writes them.
/// Each parser throws UsageError with a message that names the option.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "wardtone/core/adaptation.hpp"
#include "wardtone/core/display.hpp"
#include "wardtone/core/fovea.hpp"
#include "wardtone/core/region.hpp"
#include "wardtone/pipeline/false_color_settings.hpp"
#include "wardtone/pipeline/mapping.hpp"

namespace wardtone::option_text {

/// A finite number.
double number(const std::string& text, const std::string& option);
/// A finite number above 0.
double positive(const std::string& text, const std::string& option);
/// mean, logmean, median or a luminance in cd/m² (--adapt).
void adaptation(const std::string& text, AdaptationSettings& settings);
/// x,y,w,h in pixels, non-negative, not empty.
Region region(const std::string& text, const char* option);
/// x,y,w,h=L (--calibrate).
Calibration calibration(const std::string& text);
/// x,y[;x,y...] (--fixation).
std::vector<FixationPoint> fixations(const std::string& text);
/// H[,V] in degrees, below 180 (--fov).
std::pair<double, std::optional<double>> field_of_view(const std::string& text);
/// srgb, gamma=G, linear, pq or hlg (--encode).
TransferFunction transfer(const std::string& text);
/// A display preset's name (--display): sets Ldmax, Lda, the primaries, the
/// transfer and the bits, for the options given after it to overrule.
void display(const std::string& text, ToneMapSettings& settings);
/// relative or absolute (--intent).
IccIntent icc_intent(const std::string& text);
/// A measured display (--icc FILE): reads the profile (IoError, CorruptInput
/// or Unsupported naming the file), sets the display to it with `intent`, and
/// Ldmax (Lda = Ldmax / 2) from its luminance tag when it has one.
void icc(const std::string& path, const std::string& intent, ToneMapSettings& settings);
/// channel, hue or desaturate (--clip).
ClipMode clip(const std::string& text);
/// MIN,MAX in cd/m², 0 < MIN < MAX (--range); 0 <= MIN on a linear scale.
std::pair<double, double> luminance_range(const std::string& text,
                                          FalseColorScale scale = FalseColorScale::logarithmic);
/// log or linear (--fc-scale).
FalseColorScale false_color_scale(const std::string& text);
/// bottom, right or none (--legend).
LegendPlacement legend_placement(const std::string& text);
/// WxH in pixels, both at least 1 (--resize).
std::pair<std::int64_t, std::int64_t> picture_size(const std::string& text, const char* option);
/// absolute or relative (--units): whether the file's values are cd/m².
bool absolute_units(const std::string& text);

}  // namespace wardtone::option_text
