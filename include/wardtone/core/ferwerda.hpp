// SPDX-License-Identifier: MIT
#pragma once

/// The related operators of METHOD.md §1: mean-value mapping and Ferwerda,
/// Pattanaik, Shirley & Greenberg, "A Model of Visual Adaptation for
/// Realistic Image Synthesis", SIGGRAPH 1996, pp. 249-258, which extends
/// Ward's threshold matching to rod vision. Luminances in cd/m² (scotopic
/// cd/m² for the rods). Pure functions: no I/O, no options.

namespace wardtone {

/// Threshold-versus-intensity fits of the paper, log10 of the threshold in
/// cd/m² against log10 of the adaptation luminance. Each is a plateau (the
/// absolute threshold), a power-law knee and a Weber-law line; a point on a
/// knot belongs to the outer piece. The knee pieces as published do not meet
/// the lines exactly: the cone fit jumps by 0.0031 log units at 1.9 and the
/// rod fit by 0.0120 at -1.44 (both at about 1e-7 and 7e-6 at the plateaus).
/// These are the paper's numbers, kept as they are.
double cone_log_threshold(double log_la);  ///< log tp, photopic
double rod_log_threshold(double log_la);   ///< log ts, scotopic (log La in scotopic cd/m²)

/// The same in linear units: threshold in cd/m² at adaptation la (la <= 0
/// gives the absolute threshold, the limit of log10 la -> -inf).
double cone_threshold(double la);
double rod_threshold(double la);

/// mp = tp(lda) / tp(lwa): cone thresholds in the world map onto cone
/// thresholds on the display.
double ferwerda_cone_multiplier(double lwa, double lda);

/// ms = tp(lda) / ts(lwa_scotopic). The paper's choice: the display is seen
/// photopically (Lda is tens of cd/m²), so a rod threshold in the world must
/// become a cone threshold on the display. Ports that use ts(lda) / ts(lwa)
/// evaluate rods at a display level where they are saturated, and brighten
/// the scotopic term by ts(lda) / tp(lda), about 6.5 at Lda = 50.
double ferwerda_rod_multiplier(double lwa_scotopic, double lda);

/// The mesopic weight k of Ld = mp * Lw + k * ms * Lscot. The paper asks
/// only that it fall from 1 (scotopic world) to 0 (photopic world) across
/// the mesopic range. Here it is linear in log10 of the photopic world
/// adaptation between the limits of the mesopic range in CIE 191:2010
/// ("Recommended system for mesopic photometry based on visual
/// performance"): 0.005 and 5 cd/m². The lower limit lies just above the
/// cone plateau of cone_log_threshold (10^-2.6 = 0.0025 cd/m²), so cones add
/// almost nothing that adapts where k is still 1. Ports differ: RenderPark's
/// (Prikryl) ramps linearly from -2.5 to 0.8 log cd/m², within 0.2 log units
/// of these knots; others use a quadratic in linear luminance after Durand &
/// Dorsey 2000.
inline constexpr double mesopic_lower_luminance = 0.005;  ///< k = 1 at and below, cd/m²
inline constexpr double mesopic_upper_luminance = 5.0;    ///< k = 0 at and above, cd/m²
double mesopic_weight(double lwa);  ///< lwa <= 0 gives 1

/// What Ferwerda's operator needs besides Ward's inputs, and what it gives.
struct FerwerdaFactors {
  double mp = 1.0;            ///< cone multiplier
  double ms = 0.0;            ///< rod multiplier
  double k = 0.0;             ///< mesopic weight
  double lwa_scotopic = 0.0;  ///< the rods' world adaptation, scotopic cd/m²
};

/// lwa: photopic world adaptation (for mp and k); lwa_scotopic: the same
/// statistic of the scotopic luminance (for ms).
FerwerdaFactors ferwerda_factors(double lwa, double lwa_scotopic, double lda);

/// Scotopic luminance from CIE XYZ (Y in cd/m²): Larson's approximation,
/// Ward Larson, Rushmeier & Piatko, "A Visibility Matching Tone Reproduction
/// Operator for High Dynamic Range Scenes", IEEE TVCG 3(4), 1997:
///     Lscot = Y * (1.33 * (1 + (Y + Z) / X) - 1.68)
/// It gives 2.57 for D65 (Y = 1) and 1.29 for illuminant A, near their
/// tabulated S/P ratios (about 2.5 and 1.4). Colours outside the spectrum
/// locus can make it negative; a luminance cannot be, so it is clamped at 0,
/// as are X <= 0 and NaN (no finite answer). Inline: it runs per pixel in
/// the display path.
inline double scotopic_luminance(double x, double y, double z) {
  if (!(x > 0.0)) return 0.0;
  const double value = y * (1.33 * (1.0 + (y + z) / x) - 1.68);
  return value > 0.0 ? value : 0.0;  ///< NaN -> 0
}

/// Mean-value mapping, n = 1 / (2 * lav): the adaptation luminance lands at
/// half of the display range whatever its level, so absolute brightness is
/// lost. lav must be positive.
double mean_value_scale_factor(double lav);

}  // namespace wardtone
