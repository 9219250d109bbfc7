// SPDX-License-Identifier: MIT
#pragma once

// How a PNG says which display its codes are for: the sRGB, gAMA and cHRM
// chunks for the sRGB display (as always), cICP and, for curves an ICC
// profile can hold, iCCP beyond it. The file writer and the page's embedded
// pictures both take it from here.

#include "wardtone/core/display.hpp"
#include "wardtone/formats/png.hpp"

namespace wardtone::png {

void describe_display(WriterSettings& settings, const DisplayEncoding& encoding);

}  // namespace wardtone::png
