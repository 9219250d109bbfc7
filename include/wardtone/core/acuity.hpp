// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// Loss of acuity in dim light (METHOD.md §10.4, pcond -a): the finest
/// grating the eye resolves at an adaptation luminance, and how many of a
/// picture's pixels that grating's half cycle spans. Pure functions.

#include <cstdint>

#include "wardtone/core/view.hpp"

namespace wardtone {

/// Adaptation below this (cd/m², about the eye's absolute threshold) is
/// taken as this for acuity: the fit below falls to 0 near 6e-10.
inline constexpr double minimum_acuity_luminance = 1e-6;

/// The highest spatial frequency resolved at adaptation `la` (cd/m²),
/// cycles per degree: 17.25 atan(1.4 log10 La + 0.35) + 25.72, Ferwerda et
/// al.'s 1996 fit to Shaler's 1937 measurements, the relation Ward Larson,
/// Rushmeier and Piatko use (1997, §5.3). About 50 in daylight, 3 at 0.001,
/// 0.76 at minimum_acuity_luminance and below (black, NaN).
double visual_acuity(double la);

/// The blur that keeps only what the eye resolves at `la`, as the level of a
/// pyramid of 2×2 box means (0 = the pixel itself, 1 = 2×2 pixels, ...):
/// log2 of the pixels in the resolved grating's half cycle (Nyquist's
/// spacing: a grating of R cycles per degree needs 2R samples a degree),
/// 0 where a pixel already spans more than that. `pixels_per_degree` is the
/// picture's resolution.
double acuity_blur_level(double la, double pixels_per_degree);

/// A picture's resolution under `view`, pixels per degree: the geometric
/// mean of its two axes' (pixels over degrees), one figure for the whole
/// picture. A perspective view's pixels subtend less angle toward its edges
/// (on a 60° view about -9 % to +21 % about this mean, a quarter of a blur
/// level; more on wider views and at a fisheye's rim).
double pixels_per_degree(const View& view, std::int64_t width, std::int64_t height);

}  // namespace wardtone
