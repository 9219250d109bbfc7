// SPDX-License-Identifier: MIT
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>

#include "wardtone/formats/image.hpp"
#include "wardtone/io/input_file.hpp"

/// Portable Float Map (.pfm), METHOD.md §3.
///
/// Header: "PF" (RGB) or "Pf" (grey), whitespace, width, whitespace, height,
/// whitespace, scale, exactly one whitespace byte; then width * height *
/// channels IEEE 754 binary32 samples, rows bottom to top. A negative scale
/// means little-endian samples, a positive one big-endian; zero or a
/// non-finite scale is refused (CorruptInput). PFM has no comments: a '#'
/// where a header field should be is refused too.
///
/// Tolerance: a header ending in "\r\n" (a Windows writer's text mode) is
/// accepted when, and only when, the file size fits two terminating bytes and
/// not one; otherwise exactly one byte ends the header, as the format says.
///
/// Units and scale. The magnitude of the scale has no agreed photometric
/// meaning: Paul Debevec's description treats the field as the byte order
/// only, Netpbm's calls its magnitude a unit to be combined with "separately
/// understood unit information", most writers put ±1 and Pillow's test file
/// has 2.5. So only its sign is used: sample values are delivered as stored,
/// and a magnitude other than 1
/// is reported in ImageInfo::warnings ("PFM scale 2.5 ignored; use --scale to
/// calibrate"). ImageInfo::absolute is false, to_absolute is (1, 1, 1) and
/// the primaries are sRGB / Rec.709: a PFM file is relative unless the user
/// calibrates it.
///
/// Validation happens before any pixel memory exists: the dimensions must be
/// 1 to 2^31 (LimitExceeded above), width * height at most 2^40, and the file
/// must hold the pixels (shorter: CorruptInput "truncated: ..."; longer: a
/// warning, the extra bytes are ignored). Grey files arrive with the grey
/// value in all three channels; NaN and infinities arrive as stored.
namespace wardtone::pfm {

/// "PF" or "Pf" followed by a whitespace byte.
bool looks_like(std::span<const std::uint8_t> first_bytes);

std::unique_ptr<ImageReader> open_reader(InputFile input);

}  // namespace wardtone::pfm
