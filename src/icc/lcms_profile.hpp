// SPDX-License-Identifier: MIT
#pragma once

// Little CMS handles that release themselves, and the one way wardtone makes
// a matrix/curve RGB profile from a set of primaries.

#include <lcms2.h>

#include <memory>

#include "wardtone/core/color.hpp"

namespace wardtone::icc {

struct ProfileCloser {
  void operator()(void* profile) const { cmsCloseProfile(profile); }
};
struct CurveFreer {
  void operator()(cmsToneCurve* curve) const { cmsFreeToneCurve(curve); }
};
using Profile = std::unique_ptr<void, ProfileCloser>;
using Curve = std::unique_ptr<cmsToneCurve, CurveFreer>;

// The primaries and white with `curve` on every channel (ICC v4, as Little
// CMS writes it). Throws std::runtime_error when Little CMS cannot make it.
Profile rgb_profile(const Primaries& primaries, cmsToneCurve* curve);

}  // namespace wardtone::icc
