// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// Reduction before mapping, as Radiance's pfilt makes it (renderings are
/// made at 2-3 times the size and filtered down): a crop, then a box filter
/// to a smaller size. It streams: a reduced row is made from the input rows
/// that fall in it, read as it is asked for.

#include <cstdint>
#include <memory>
#include <optional>
#include <utility>

#include "wardtone/core/region.hpp"
#include "wardtone/formats/image.hpp"

namespace wardtone {

/// What to reduce a picture to. The crop comes first, in the input's pixels;
/// the size then applies to the cropped picture.
struct Reduction {
  std::optional<Region> crop;  ///< --crop x,y,w,h
  /// --downsample N: pfilt -x /N -y /N, each side round(side / N).
  std::int64_t downsample = 1;
  std::optional<std::pair<std::int64_t, std::int64_t>> resize;  ///< --resize WxH: pfilt -x W -y H

  bool reduces() const { return crop.has_value() || downsample != 1 || resize.has_value(); }
};

/// The reduced picture's header, from its input's: the size; the data
/// window, cropped and then narrowed to the reduced pixels whose box lies
/// wholly inside it; PIXASPECT by pfilt's rule (times (W'/W) / (H'/H) of the
/// cropped W x H, unless that lies within 2% of 1); the VIEW, narrowed and
/// shifted by a crop (cropped_view), unchanged by a box filter. Exposure and colour correction stay,
/// since a box mean keeps the file's units. Throws InvalidSetting (subject
/// the option) for a crop outside the picture, a size larger than the
/// input or a fisheye VIEW under a crop.
ImageInfo reduced_info(const ImageInfo& input, const Reduction& reduction);

/// Reads `input` reduced: each pixel the mean of the input pixels (x, y)
/// of the crop with floor(x * W' / W) and floor(y * H' / H) its column and
/// row, pfilt's box filter (-1 -b; its Gaussian -r is not offered). Returns
/// `input` itself when the reduction reduces nothing.
std::unique_ptr<ImageReader> reduce(std::unique_ptr<ImageReader> input, const Reduction& reduction);

}  // namespace wardtone
