// SPDX-License-Identifier: MIT
// Internal to DisplayMapper: the mapping of one pixel, and a kernel that
// does the same for four pixels at a time with AVX2, bit for bit.
#pragma once

#include <cstddef>
#include <cstdint>

#include "core/display_quantiser.hpp"
#include "wardtone/core/display.hpp"

namespace wardtone::detail {

// Copied into locals by the loops: see DisplayQuantiser::Table.
struct MappingSettings {
  Mat3 matrix;
  DisplayQuantiser::Table quantiser;
  ClipMode clip;
  const HlgOotf* hlg = nullptr;  // set for map_pixel<_, true>
  Vec3 weights{};                // the display's luminance weights, for desaturate
};

// One pixel: matrix, rods (when with_scotopic), clipping, the inverse HLG
// OOTF (when with_hlg), codes. Returns 1 when clipping showed the pixel
// darker than asked (clipped_high).
template <bool with_scotopic, bool with_hlg = false, typename Code>
inline int map_pixel(const MappingSettings& settings, const ScotopicTerm* scotopic, const float* in, Code* out) {
  const Mat3& m = settings.matrix;
  const double r = in[0], g = in[1], b = in[2];
  Vec3 d{display_channel(m[0], r, g, b), display_channel(m[1], r, g, b), display_channel(m[2], r, g, b)};
  if constexpr (with_scotopic) {
    const double rods = scotopic->display_value(r, g, b);
    for (double& v : d) v += rods;
  }
  // Without a branch, which would mispredict wherever clipping is common.
  const int clipped = settings.clip == ClipMode::desaturate
                          ? static_cast<int>(clipped_high(d, ClipMode::desaturate, settings.weights))
                          : static_cast<int>(d[0] > 1.0) | static_cast<int>(d[1] > 1.0) | static_cast<int>(d[2] > 1.0);
  d = clip_to_display(d, settings.clip, settings.weights);
  if constexpr (with_hlg) d = settings.hlg->scene_from_display(d);
  out[0] = static_cast<Code>(settings.quantiser.clipped_code(d[0]));
  out[1] = static_cast<Code>(settings.quantiser.clipped_code(d[1]));
  out[2] = static_cast<Code>(settings.quantiser.clipped_code(d[2]));
  return clipped;
}

// True when this CPU can run map_pixels_avx2.
bool avx2_kernel_available();

// map_pixel<false> for `pixels` pixels, 8-bit codes; the quantiser
// must have its single-boundary buckets. The double arithmetic is the
// scalar one, operation for operation (no fused multiply-adds), so every
// code matches; groups of four holding a NaN result (and, with hue
// or desaturating clipping, an infinite one) and the last pixels go through
// map_pixel.
// Returns the clipped count. Only where avx2_kernel_available().
std::int64_t map_pixels_avx2(const MappingSettings& settings, const float* in, std::uint8_t* out, std::size_t pixels);

// True when this CPU can run map_pixels_avx512.
bool avx512_kernel_available();

// map_pixels_avx2's results, eight pixels at a time, for the channel and hue
// clips (desaturation is handed to map_pixels_avx2). Only where
// avx512_kernel_available().
std::int64_t map_pixels_avx512(const MappingSettings& settings, const float* in, std::uint8_t* out,
                               std::size_t pixels);

// The kernel's quantiser alone, for tests: codes of `count` values in 0..1
// through the single-boundary buckets. Only where avx2_kernel_available().
void clipped_codes_avx2(const DisplayQuantiser::Table& table, const double* linear, std::uint32_t* codes,
                        std::size_t count);

}  // namespace wardtone::detail
