// SPDX-License-Identifier: MIT
#pragma once

/// Ward's contrast-based scale factor (Ward 1994, Graphics Gems IV): a contrast
/// that is just visible in the world is just visible on the display.
/// Luminances in cd/m². Pure functions: no I/O, no options.

namespace wardtone {

/// Blackwell's threshold-versus-intensity: the smallest visible luminance step
/// at adaptation luminance la.
double blackwell_threshold(double la);

/// m with blackwell_threshold(lda) == m * blackwell_threshold(lwa).
double ward_multiplier(double lwa, double lda);

/// n = m / ldmax: world cd/m² to display input in 0..1.
double ward_scale_factor(double lwa, double lda, double ldmax);

struct DisplayParameters {
  double ldmax = 100.0;  ///< display maximum luminance, cd/m²
  double lda = 50.0;     ///< viewer's display adaptation, cd/m²
};

}  // namespace wardtone
