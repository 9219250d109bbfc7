// SPDX-License-Identifier: MIT
// What each fuzz target does with one input, shared with
// tests/formats/crashers_test.cpp so that a kept crasher replays exactly the
// path that crashed. Header-only: the targets are single files.
//
// The contract under test: whatever the bytes, a reader or the conversion
// either succeeds or throws wardtone::Error. Anything else escaping (a
// std::logic_error, a bad_alloc, a bare exception from a library) reaches
// libFuzzer as an uncaught exception, which it reports as a crash, as it does
// ASan and UBSan findings and broken invariants (require below).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "../src/formats/openexr/exr_detail.hpp"
#include "../src/formats/pfm/pfm_detail.hpp"
#include "../src/formats/radiance/radiance_detail.hpp"
#include "../src/formats/tiff/tiff_detail.hpp"
#include "wardtone/core/color.hpp"
#include "wardtone/core/errors.hpp"
#include "wardtone/formats/image.hpp"
#include "wardtone/formats/openexr.hpp"
#include "wardtone/formats/pfm.hpp"
#include "wardtone/formats/radiance.hpp"
#include "wardtone/convert.hpp"
#include "wardtone/formats/format_table.hpp"
#include "wardtone/formats/tiff.hpp"
#include "wardtone/io/input_file.hpp"
#include "wardtone/io/output_file.hpp"
#include "wardtone/pipeline/tone_map.hpp"

namespace wardtone::fuzz {

// Pictures the readers accept can claim 2^40 pixels from a few bytes (old
// RLE, a compressed EXR of constant value); reading them would spend the
// fuzzer's time on allocation and decoding loops rather than on parsing,
// and a megapixel already takes seconds under the sanitizers. Headers
// beyond these sizes are parsed and then left unread.
inline constexpr std::int64_t max_side = std::int64_t{1} << 14;
inline constexpr std::int64_t max_pixels = std::int64_t{1} << 20;

inline bool worth_reading(const ImageInfo& info) {
  return info.width <= max_side && info.height <= max_side && info.width * info.height <= max_pixels;
}

// An invariant the readers promise beyond "no crash"; broken, it is a finding.
inline void require(bool condition, const char* what) {
  if (condition) return;
  std::fprintf(stderr, "fuzz invariant broken: %s\n", what);
  std::abort();
}

inline void check_info(const ImageInfo& info) {
  require(info.width >= 1 && info.height >= 1, "a reader opened a picture without pixels");
  require(luminance_weights(info.primaries).has_value(), "a reader delivered unusable primaries");
  for (double factor : info.to_absolute)
    require(std::isfinite(factor) && factor > 0.0, "a reader delivered a unit factor that is not positive and finite");
  if (info.data_window) {
    const Region& w = *info.data_window;
    require(w.x >= 0 && w.y >= 0 && w.width >= 0 && w.height >= 0 && w.x + w.width <= info.width &&
                w.y + w.height <= info.height,
            "the data window lies outside the picture");
  }
}

// A cheap digest of the input, to vary band sizes and settings from one
// input to the next while each input still replays the same way.
inline std::uint32_t digest(const std::uint8_t* data, std::size_t size) {
  std::uint32_t hash = 2166136261u;  // FNV-1a
  for (std::size_t i = 0; i < size; ++i) hash = (hash ^ data[i]) * 16777619u;
  return hash ^ static_cast<std::uint32_t>(size);
}

// Half the inputs are read in 2 to 16 bands instead of the default (one
// band for any picture within the limits above), so that band edges,
// refills and restarts across them are exercised. Never more bands: the
// readers that cannot stream (Radiance +Y and X-major orders, transposed
// TIFF strips) decode the file again for each band, by design.
inline std::size_t band_bytes(std::uint32_t hash, const ImageInfo& info, std::size_t default_bytes) {
  if (hash % 2 == 0) return default_bytes;
  const auto picture = static_cast<std::size_t>(info.width * info.height) * 3 * sizeof(float);
  const std::size_t bands = 2 + (hash >> 1) % 15;
  return std::max<std::size_t>(1, picture / bands);
}

// Both passes, as the conversion makes them, with a restart in the middle
// of the first so that a half-read band or strip decoder is restarted too.
inline void read_picture(ImageReader& reader) {
  const ImageInfo& info = reader.info();
  std::vector<float> row(static_cast<std::size_t>(info.width) * 3);
  for (std::int64_t y = 0; y < info.height / 2; ++y) reader.read_row(row);
  reader.restart();
  for (int pass = 0; pass < 2; ++pass) {
    for (std::int64_t y = 0; y < info.height; ++y) reader.read_row(row);
    reader.restart();
  }
}

// `open(input, band_bytes)` opens the reader under test.
template <class Open>
void read_with(const std::uint8_t* data, std::size_t size, const char* name, std::size_t default_band, Open open) {
  std::unique_ptr<ImageReader> reader = open(InputFile::from_memory(name, data, size), default_band);
  check_info(reader->info());
  if (!worth_reading(reader->info())) return;
  const std::size_t band = band_bytes(digest(data, size), reader->info(), default_band);
  if (band != default_band) reader = open(InputFile::from_memory(name, data, size), band);
  read_picture(*reader);
}

// The paths the targets take, throwing whatever the library throws.

inline void read_radiance(const std::uint8_t* data, std::size_t size) {
  read_with(data, size, "fuzz.hdr", radiance::detail::default_band_bytes,
            [](InputFile input, std::size_t band) { return radiance::detail::open_reader(std::move(input), band); });
}

inline void read_pfm(const std::uint8_t* data, std::size_t size) {
  read_with(data, size, "fuzz.pfm", pfm::detail::default_band_bytes,
            [](InputFile input, std::size_t band) { return pfm::detail::open_reader(std::move(input), band); });
}

inline void read_openexr(const std::uint8_t* data, std::size_t size) {
  // Now and then a part by index, for multi-part files.
  const std::uint32_t hash = digest(data, size);
  openexr::ReaderSettings settings;
  if ((hash >> 8) % 8 == 7) settings.part = std::to_string((hash >> 11) % 3);
  read_with(data, size, "fuzz.exr", openexr::detail::default_band_bytes, [&](InputFile input, std::size_t band) {
    return openexr::detail::open_reader(std::move(input), settings, band);
  });
}

inline void read_tiff(const std::uint8_t* data, std::size_t size) {
  read_with(data, size, "fuzz.tif", tiff::detail::default_band_bytes,
            [](InputFile input, std::size_t band) { return tiff::detail::open_reader(std::move(input), band); });
}

// The whole conversion as the program makes it (convert(), detection by
// content, analysis, rendering) into a PNG kept in memory. The settings vary
// with the input so that every adaptation kind, depth, transfer and clip
// mode meets the readers' output.
inline void convert(const std::uint8_t* data, std::size_t size) {
  const std::uint32_t hash = digest(data, size);
  // The header first: pictures beyond the limits above stop here.
  const ImageInfo info = open_image(InputFile::from_memory("fuzz.input", data, size))->info();
  check_info(info);
  if (!worth_reading(info)) return;

  ConvertRequest request;
  request.input = "fuzz.input";
  request.output = "fuzz.png";
  ToneMapSettings& settings = request.settings;
  const AdaptationKind kinds[] = {AdaptationKind::mean, AdaptationKind::logmean, AdaptationKind::median,
                                  AdaptationKind::fixed};
  settings.adaptation.kind = kinds[hash % 4];
  settings.adaptation.fixed_luminance = 100.0;
  if ((hash >> 2) % 4 == 0) settings.adaptation.region = Region{0, 0, (info.width + 1) / 2, (info.height + 1) / 2};
  if ((hash >> 4) % 4 == 0) settings.adaptation.exclude_above = 17900.0;
  if (!info.absolute) settings.scale = 2.0;
  // A 16-bit quantiser costs ~100 ms to build under the sanitizers,
  // whatever the picture: rare, so the fuzzer keeps its pace.
  settings.encoding.bits = (hash >> 6) % 16 == 0 ? 16 : 8;
  const TransferFunction::Kind transfers[] = {TransferFunction::Kind::srgb, TransferFunction::Kind::gamma,
                                              TransferFunction::Kind::linear};
  settings.encoding.transfer.kind = transfers[(hash >> 10) % 3];
  settings.encoding.clip = (hash >> 12) % 2 == 0 ? ClipMode::channel : ClipMode::hue;
  MemorySink png("fuzz.png");
  request.output_sink = &png;
  wardtone::convert(InputFile::from_memory("fuzz.input", data, size), request);
}

// The target named by its folder under tests/data/crashers ("radiance",
// "pfm", "openexr", "tiff", "pipeline"); false for an unknown name.
inline bool run_target(const std::string& target, const std::uint8_t* data, std::size_t size) {
  if (target == "radiance") {
    read_radiance(data, size);
  } else if (target == "pfm") {
    read_pfm(data, size);
  } else if (target == "openexr") {
    read_openexr(data, size);
  } else if (target == "tiff") {
    read_tiff(data, size);
  } else if (target == "pipeline") {
    convert(data, size);
  } else {
    return false;
  }
  return true;
}

// What the fuzz targets call: a refused file is the outcome every broken
// input should have, so wardtone::Error ends the run quietly.
inline void fuzz_target(const std::string& target, const std::uint8_t* data, std::size_t size) {
  try {
    run_target(target, data, size);
  } catch (const Error&) {
  }
}

}  // namespace wardtone::fuzz
