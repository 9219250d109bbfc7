// SPDX-License-Identifier: MIT
#include "icc/lcms_profile.hpp"

#include <stdexcept>

namespace wardtone::icc {

Profile rgb_profile(const Primaries& p, cmsToneCurve* curve) {
  const cmsCIExyY white{p.white.x, p.white.y, 1.0};
  const cmsCIExyYTRIPLE primaries{{p.red.x, p.red.y, 1.0}, {p.green.x, p.green.y, 1.0}, {p.blue.x, p.blue.y, 1.0}};
  cmsToneCurve* curves[3] = {curve, curve, curve};
  Profile profile(cmsCreateRGBProfile(&white, &primaries, curves));
  if (!profile) throw std::runtime_error("Little CMS cannot make a profile of these primaries");
  return profile;
}

}  // namespace wardtone::icc
