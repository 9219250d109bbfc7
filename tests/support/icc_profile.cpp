// SPDX-License-Identifier: MIT
#include "support/icc_profile.hpp"

#include <lcms2.h>

namespace wardtone::testing {

std::string rgb_icc_profile(const Primaries& primaries, double gamma, double luminance) {
  const cmsCIExyY white{primaries.white.x, primaries.white.y, 1.0};
  const cmsCIExyYTRIPLE colorants{{primaries.red.x, primaries.red.y, 1.0},
                                  {primaries.green.x, primaries.green.y, 1.0},
                                  {primaries.blue.x, primaries.blue.y, 1.0}};
  cmsToneCurve* curve = cmsBuildGamma(nullptr, gamma);
  cmsToneCurve* curves[3] = {curve, curve, curve};
  cmsHPROFILE profile = cmsCreateRGBProfile(&white, &colorants, curves);
  cmsFreeToneCurve(curve);
  if (luminance > 0.0) {
    const cmsCIEXYZ tag{0.0, luminance, 0.0};
    cmsWriteTag(profile, cmsSigLuminanceTag, &tag);
  }
  cmsUInt32Number size = 0;
  cmsSaveProfileToMem(profile, nullptr, &size);
  std::string bytes(size, '\0');
  cmsSaveProfileToMem(profile, bytes.data(), &size);
  cmsCloseProfile(profile);
  return bytes;
}

}  // namespace wardtone::testing
