// SPDX-License-Identifier: MIT
#include "formats/png/png_display.hpp"

#include <array>

#include "formats/cicp.hpp"
#include "icc/display_profile.hpp"

namespace wardtone::png {

void describe_display(WriterSettings& settings, const DisplayEncoding& encoding) {
  settings.transfer = encoding.transfer;
  settings.cicp.reset();
  settings.icc_profile.clear();
  if (!detail::beyond_srgb(encoding)) return;
  if (const auto cicp = detail::cicp_of(encoding))
    settings.cicp = std::array{cicp->primaries, cicp->transfer, cicp->matrix, cicp->full_range};
  settings.icc_profile = icc::display_profile(encoding);
}

}  // namespace wardtone::png
