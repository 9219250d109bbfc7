// SPDX-License-Identifier: MIT
#include "wardtone/core/ward.hpp"

#include <cmath>

namespace wardtone {

double blackwell_threshold(double la) { return 0.0594 * std::pow(1.219 + std::pow(la, 0.4), 2.5); }

double ward_multiplier(double lwa, double lda) {
  return std::pow((1.219 + std::pow(lda, 0.4)) / (1.219 + std::pow(lwa, 0.4)), 2.5);
}

double ward_scale_factor(double lwa, double lda, double ldmax) { return ward_multiplier(lwa, lda) / ldmax; }

}  // namespace wardtone
