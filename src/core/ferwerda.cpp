// SPDX-License-Identifier: MIT
#include "wardtone/core/ferwerda.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace wardtone {
namespace {

// log10 that keeps la <= 0 on the plateau: log10(0) is -inf, which the
// plateau comparison takes, while a negative la would give NaN.
double log_adaptation(double la) { return la > 0.0 ? std::log10(la) : -std::numeric_limits<double>::infinity(); }

}  // namespace

double cone_log_threshold(double log_la) {
  if (log_la <= -2.6) return -0.72;
  if (log_la >= 1.9) return log_la - 1.255;
  return std::pow(0.249 * log_la + 0.65, 2.7) - 0.72;
}

double rod_log_threshold(double log_la) {
  if (log_la <= -3.94) return -2.86;
  if (log_la >= -1.44) return log_la - 0.395;
  // (0.405 log La + 1.6) is the base: a widely used port raises 2.18 to it
  // instead, which is 1.25 log units off at log La = -2 and a log unit off
  // the plateau at the knot.
  return std::pow(0.405 * log_la + 1.6, 2.18) - 2.86;
}

double cone_threshold(double la) { return std::pow(10.0, cone_log_threshold(log_adaptation(la))); }

double rod_threshold(double la) { return std::pow(10.0, rod_log_threshold(log_adaptation(la))); }

double ferwerda_cone_multiplier(double lwa, double lda) { return cone_threshold(lda) / cone_threshold(lwa); }

double ferwerda_rod_multiplier(double lwa_scotopic, double lda) {
  return cone_threshold(lda) / rod_threshold(lwa_scotopic);
}

double mesopic_weight(double lwa) {
  if (!(lwa > mesopic_lower_luminance)) return 1.0;
  if (lwa >= mesopic_upper_luminance) return 0.0;
  const double lower = std::log10(mesopic_lower_luminance), upper = std::log10(mesopic_upper_luminance);
  return (upper - std::log10(lwa)) / (upper - lower);
}

FerwerdaFactors ferwerda_factors(double lwa, double lwa_scotopic, double lda) {
  FerwerdaFactors factors;
  factors.mp = ferwerda_cone_multiplier(lwa, lda);
  factors.ms = ferwerda_rod_multiplier(lwa_scotopic, lda);
  factors.k = mesopic_weight(lwa);
  factors.lwa_scotopic = lwa_scotopic;
  return factors;
}

double mean_value_scale_factor(double lav) {
  if (!(lav > 0.0) || !std::isfinite(lav))
    throw std::invalid_argument("mean-value mapping needs a positive, finite adaptation luminance");
  return 1.0 / (2.0 * lav);
}

}  // namespace wardtone
