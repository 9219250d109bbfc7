// SPDX-License-Identifier: MIT
#include "icc/icc_transform.hpp"

#include <cmath>
#include <memory>
#include <stdexcept>
#include <vector>

#include "icc/lcms_profile.hpp"
#include "wardtone/core/errors.hpp"

namespace wardtone::detail {
namespace {

using icc::Profile;

// The working space as a profile: BT.2020 (or any) primaries, linear.
Profile working_profile(const Primaries& primaries) {
  const icc::Curve linear(cmsBuildGamma(nullptr, 1.0));
  return icc::rgb_profile(primaries, linear.get());
}

}  // namespace

IccTransform::IccTransform(std::span<const std::uint8_t> device_profile, const Primaries& working, IccIntent intent,
                           int bits)
    : bits_(bits) {
  if (bits != 8 && bits != 16) throw Unsupported("--icc", "an ICC display takes 8 or 16 bits per sample");
  Profile device(cmsOpenProfileFromMem(device_profile.data(), static_cast<cmsUInt32Number>(device_profile.size())));
  if (!device) throw CorruptInput("--icc", "Little CMS cannot read this ICC profile");
  const Profile input = working_profile(working);
  // Float in and out: only then does Little CMS keep its float pipeline,
  // which neither clamps the working values (the device's channels clip,
  // below) nor rounds them to 16 bits on the way. No cache: one transform
  // serves every thread. No optimisation: a precalculated LUT would cost
  // codes near black.
  transform_ = cmsCreateTransform(input.get(), TYPE_RGB_FLT, device.get(), TYPE_RGB_FLT,
                                  intent == IccIntent::absolute ? INTENT_ABSOLUTE_COLORIMETRIC
                                                                : INTENT_RELATIVE_COLORIMETRIC,
                                  cmsFLAGS_NOCACHE | cmsFLAGS_NOOPTIMIZE);
  if (transform_ == nullptr) throw Unsupported("--icc", "Little CMS cannot take colours to this profile's display");
  inverse_ = cmsCreateTransform(device.get(), TYPE_RGB_FLT, input.get(), TYPE_RGB_FLT,
                                intent == IccIntent::absolute ? INTENT_ABSOLUTE_COLORIMETRIC
                                                              : INTENT_RELATIVE_COLORIMETRIC,
                                cmsFLAGS_NOCACHE | cmsFLAGS_NOOPTIMIZE);
  if (inverse_ == nullptr) throw Unsupported("--icc", "Little CMS cannot take this profile's display colours back");
}

IccTransform::~IccTransform() {
  if (transform_ != nullptr) cmsDeleteTransform(transform_);
  if (inverse_ != nullptr) cmsDeleteTransform(inverse_);
}

void IccTransform::emitted(const std::uint16_t* codes, float* linear, std::size_t pixels) const {
  const float max_code = bits_ == 8 ? 255.0f : 65535.0f;
  std::vector<float> device(pixels * 3);
  for (std::size_t i = 0; i < device.size(); ++i) device[i] = static_cast<float>(codes[i]) / max_code;
  cmsDoTransform(inverse_, device.data(), linear, static_cast<cmsUInt32Number>(pixels));
}

template <typename Code>
void IccTransform::quantise(const float* linear, Code* codes, std::size_t pixels) const {
  std::vector<float> device(pixels * 3);
  cmsDoTransform(transform_, linear, device.data(), static_cast<cmsUInt32Number>(pixels));
  // Each device channel clamped to its range (NaN to 0), then the codes.
  const double max_code = bits_ == 8 ? 255.0 : 65535.0;
  for (std::size_t i = 0; i < device.size(); ++i) {
    const double v = device[i] > 0.0f ? (device[i] < 1.0f ? device[i] : 1.0f) : 0.0f;
    codes[i] = static_cast<Code>(std::lround(v * max_code));
  }
}

void IccTransform::apply(const float* linear, std::uint8_t* codes, std::size_t pixels) const {
  if (bits_ != 8) throw std::logic_error("IccTransform: 8-bit codes from a 16-bit transform");
  quantise(linear, codes, pixels);
}

void IccTransform::apply(const float* linear, std::uint16_t* codes, std::size_t pixels) const {
  quantise(linear, codes, pixels);
}

}  // namespace wardtone::detail
