// SPDX-License-Identifier: MIT
// The decoders' inputs: the workload's picture written once per process in
// each format and encoding that wardtone reads, by code other than the
// reader under test where the format allows (OpenEXR and libtiff
// themselves; Radiance and PFM bytes put together here).
#pragma once

#include <filesystem>

namespace wardtone::bench {

enum class DecoderInput {
  radiance_new_rle,  // the usual Radiance file (and what the peers get)
  radiance_old_rle,  // Radiance's older run-length scheme
  radiance_flat,     // uncompressed RGBE
  openexr_zip,       // HALF R, G, B scanlines
  openexr_piz,
  openexr_none,
  tiff_float,        // 32-bit IEEE RGB, uncompressed strips
  tiff_logluv,       // LogLuv 32 (SGILOG) with STONITS
  // Orders whose file scanlines cross display rows (decoded once into a
  // display-order spool): Radiance "+X W -Y H" (columns, new RLE) and a
  // float TIFF with Orientation 6 (right-top: file rows are columns), its
  // planes interleaved or separate (one Deflate strip per plane).
  radiance_x_major,
  tiff_float_orientation6,
  tiff_float_orientation6_separate,
  pfm,
};

// The file, made in the scratch folder on the first call for each input.
const std::filesystem::path& decoder_input(DecoderInput input);

}  // namespace wardtone::bench
