// SPDX-License-Identifier: MIT
#include "wardtone/core/icc_display.hpp"

#include <cmath>

#include "icc/lcms_profile.hpp"
#include "wardtone/core/errors.hpp"

namespace wardtone {

IccDisplay describe_icc_profile(std::span<const std::uint8_t> profile, const std::string& subject) {
  icc::Profile handle(cmsOpenProfileFromMem(profile.data(), static_cast<cmsUInt32Number>(profile.size())));
  if (!handle) throw CorruptInput(subject, "Little CMS cannot read this ICC profile");
  if (cmsGetColorSpace(handle.get()) != cmsSigRgbData)
    throw Unsupported(subject, "the ICC profile is not an RGB display's");
  if (!cmsIsIntentSupported(handle.get(), INTENT_RELATIVE_COLORIMETRIC, LCMS_USED_AS_OUTPUT))
    throw Unsupported(subject, "the ICC profile cannot take colours to the display (no output direction)");

  IccDisplay display;
  char text[256] = {};
  if (cmsGetProfileInfoASCII(handle.get(), cmsInfoDescription, "en", "US", text, sizeof text) > 0)
    display.description = text;
  // The media white as measured: v4 profiles store D50 in 'wtpt' and the
  // adaptation that led there in 'chad', which undoes to the display's own.
  cmsCIEXYZ white = *cmsD50_XYZ();
  if (const auto* wtpt = static_cast<const cmsCIEXYZ*>(cmsReadTag(handle.get(), cmsSigMediaWhitePointTag)))
    white = *wtpt;
  if (const auto* chad = static_cast<const cmsFloat64Number*>(cmsReadTag(handle.get(), cmsSigChromaticAdaptationTag))) {
    const Mat3 adaptation{{{chad[0], chad[1], chad[2]}, {chad[3], chad[4], chad[5]}, {chad[6], chad[7], chad[8]}}};
    if (const std::optional<Mat3> undo = inverse(adaptation)) {
      const Vec3 own = multiply(*undo, Vec3{white.X, white.Y, white.Z});
      white = {own[0], own[1], own[2]};
    }
  }
  const double sum = white.X + white.Y + white.Z;
  if (!(sum > 0.0) || !std::isfinite(sum)) throw CorruptInput(subject, "the ICC profile's white point is unusable");
  display.white = {white.X / sum, white.Y / sum};
  if (const auto* lumi = static_cast<const cmsCIEXYZ*>(cmsReadTag(handle.get(), cmsSigLuminanceTag)))
    if (std::isfinite(lumi->Y) && lumi->Y > 0.0) display.luminance = lumi->Y;
  return display;
}

Primaries icc_working_primaries(const IccDisplay& display, IccIntent intent) {
  Primaries primaries = bt2020_primaries;
  if (intent == IccIntent::relative) primaries.white = display.white;
  return primaries;
}

}  // namespace wardtone
