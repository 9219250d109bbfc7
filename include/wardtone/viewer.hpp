// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// The interactive viewer page: one self-contained HTML file in which a
/// click fixates, a hover probes cd/m² and the picture is re-mapped at once
/// (README, "The viewer page"). ConvertRequest::viewer_path asks for it beside any
/// conversion; view() makes it alone.

#include <cstdint>
#include <string>

#include "wardtone/convert.hpp"

namespace wardtone {

/// `wardtone view`: the page of request.viewer_path and nothing else (no
/// display image: request.output and output_format are ignored; a report
/// is still written when asked). The display pass still runs, since the
/// page's picture rides along it; its codes go nowhere.
ConvertResult view(ConvertRequest request);

/// The text of --viewer-size: a whole number of pixels, or 0 or "full" for
/// the full resolution. Throws UsageError naming --viewer-size.
std::int64_t viewer_size_option(const std::string& text);

}  // namespace wardtone
