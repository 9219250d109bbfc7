// SPDX-License-Identifier: MIT
#pragma once

// Linear display colours to a measured display's codes through Little CMS:
// DisplayMapper's last step when the display is an ICC profile.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>

#include "wardtone/core/color.hpp"
#include "wardtone/core/icc_display.hpp"

namespace wardtone::detail {

class IccTransform {
 public:
  // From linear RGB in `working` primaries (1 = Ldmax, clipped to 0..1) to
  // the device's 8- or 16-bit codes. Throws CorruptInput / Unsupported as
  // describe_icc_profile does, Unsupported for other depths.
  IccTransform(std::span<const std::uint8_t> device_profile, const Primaries& working, IccIntent intent, int bits);
  ~IccTransform();
  IccTransform(const IccTransform&) = delete;
  IccTransform& operator=(const IccTransform&) = delete;

  // `pixels` RGB triples; thread-safe (the transform keeps no cache).
  void apply(const float* linear, std::uint8_t* codes, std::size_t pixels) const;
  void apply(const float* linear, std::uint16_t* codes, std::size_t pixels) const;
  int bits() const { return bits_; }
  // The way back: what the device shows for `pixels` code triples, as linear
  // working RGB (1 = Ldmax) through the profile's own curves and colorants,
  // so that the visibility map sees the light the monitor makes, not the
  // light a transfer function would.
  void emitted(const std::uint16_t* codes, float* linear, std::size_t pixels) const;

 private:
  template <typename Code>
  void quantise(const float* linear, Code* codes, std::size_t pixels) const;

  void* transform_ = nullptr;  // cmsHTRANSFORM
  void* inverse_ = nullptr;    // cmsHTRANSFORM, device to working
  int bits_ = 8;
};

}  // namespace wardtone::detail
