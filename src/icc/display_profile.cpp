// SPDX-License-Identifier: MIT
#include "icc/display_profile.hpp"

#include <stdexcept>

#include "icc/lcms_profile.hpp"

namespace wardtone::icc {
namespace {

// The curve as an ICC parametric curve of display light from the code.
Curve tone_curve(const TransferFunction& transfer) {
  switch (transfer.kind) {
    case TransferFunction::Kind::srgb: {
      // IEC 61966-2-1 as ICC type 4: Y = ((X + 0.055) / 1.055)^2.4 above 0.04045, X / 12.92 below.
      const cmsFloat64Number parameters[5] = {2.4, 1.0 / 1.055, 0.055 / 1.055, 1.0 / 12.92, 0.04045};
      return Curve(cmsBuildParametricToneCurve(nullptr, 4, parameters));
    }
    case TransferFunction::Kind::gamma:
      return Curve(cmsBuildGamma(nullptr, transfer.gamma));
    case TransferFunction::Kind::linear:
      return Curve(cmsBuildGamma(nullptr, 1.0));
    case TransferFunction::Kind::pq:
    case TransferFunction::Kind::hlg:
      break;
  }
  return nullptr;
}

}  // namespace

std::vector<std::uint8_t> display_profile(const DisplayEncoding& encoding) {
  if (!encoding.icc_profile.empty()) return encoding.icc_profile;  // a measured display's own
  Curve curve = tone_curve(encoding.transfer);
  if (!curve) return {};
  Profile profile = rgb_profile(encoding.primaries, curve.get());
  cmsSetProfileVersion(profile.get(), 4.3);
  cmsUInt32Number size = 0;
  if (!cmsSaveProfileToMem(profile.get(), nullptr, &size))
    throw std::runtime_error("Little CMS cannot write the display's profile");
  std::vector<std::uint8_t> bytes(size);
  if (!cmsSaveProfileToMem(profile.get(), bytes.data(), &size))
    throw std::runtime_error("Little CMS cannot write the display's profile");
  bytes.resize(size);
  return bytes;
}

}  // namespace wardtone::icc
