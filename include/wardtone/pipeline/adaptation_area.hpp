// SPDX-License-Identifier: MIT
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "wardtone/core/adaptation.hpp"
#include "wardtone/core/fovea.hpp"
#include "wardtone/core/view.hpp"
#include "wardtone/formats/image.hpp"

namespace wardtone {

/// Where the viewer looks: fixation points and the fovea's angular size.
struct Gaze {
  std::vector<FixationPoint> fixations;
  double fovea_degrees = 1.0;
  /// --fov H[,V]: a perspective view of that field, for pictures whose header
  /// says nothing (or says something the user overrules).
  std::optional<std::pair<double, std::optional<double>>> field_of_view;
};

/// The view used for visual angles: --fov, else the picture's VIEW header,
/// else pcond's 40 degree perspective.
View picture_view(const ImageInfo& info, const Gaze& gaze);

/// The statistic's area for this picture: the user's rectangle, narrowed to
/// the data window, to the fisheye's image circle, and to the foveal discs
/// around the fixation points.
struct ResolvedArea {
  AdaptationSettings adaptation;
  View view;
  std::shared_ptr<const FovealArea> fovea;  ///< null without fixation points
};

ResolvedArea resolve_adaptation_area(const AdaptationSettings& requested, const ImageInfo& info, const Gaze& gaze);

}  // namespace wardtone
