// SPDX-License-Identifier: MIT
// IEEE half-precision samples to floats, F16C's eight at a time where the
// CPU has it: OpenEXR keeps a decoded HALF picture as halves, and every
// pass converts its rows again. Imath's table lookup, which is the rest's
// path, costs a load per sample and showed as 6 % of a 1080p PIZ frame.
#pragma once

#include <cstddef>
#include <cstdint>

namespace wardtone::openexr {

/// out[i] = in[i] as a float, for `count` halves (bit patterns). Exact for
/// every number and infinity; a NaN stays a NaN (F16C quiets a signalling
/// one, as arithmetic would; Imath's table keeps it), which every pass treats alike.
void halves_to_floats(const std::uint16_t* in, float* out, std::size_t count);

}  // namespace wardtone::openexr
