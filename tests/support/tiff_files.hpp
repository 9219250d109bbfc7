// SPDX-License-Identifier: MIT
#pragma once

// TIFF files for tests, made and read with plain libtiff (never through
// wardtone's TIFF code), so that the reader and writer are checked against
// an independent party. Failures throw std::runtime_error.

#include <tiffio.h>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace wardtone::testing {

// libtiff over a byte vector.
class MemoryTiff {
 public:
  // mode as for TIFFOpen: "w", "wb" (big-endian), "w8" (BigTIFF), ...
  static MemoryTiff create(const char* mode = "w");
  static MemoryTiff open(std::vector<std::uint8_t> bytes);
  static MemoryTiff open(const std::filesystem::path& path);

  MemoryTiff(MemoryTiff&&) noexcept;
  MemoryTiff& operator=(MemoryTiff&&) = delete;
  ~MemoryTiff();

  TIFF* get() const { return tiff_; }
  // Closes the TIFF (writing its directory) and returns the file's bytes.
  std::vector<std::uint8_t> finish();

  struct Buffer {
    std::vector<std::uint8_t> bytes;
    std::uint64_t position = 0;
  };

 private:
  MemoryTiff(std::unique_ptr<Buffer> buffer, TIFF* tiff) : buffer_(std::move(buffer)), tiff_(tiff) {}
  std::unique_ptr<Buffer> buffer_;
  TIFF* tiff_ = nullptr;
};

// Throws std::runtime_error naming `what` when a libtiff call returned 0 or less.
void check_tiff(long long result, const char* what);

// A float, half or LogLuv picture as a file stores it. value(column, row,
// sample) gives each stored sample; for LogLuv (photometric LOGLUV or
// LOGL) they are X, Y, Z (or Y), encoded by libtiff from floats.
struct StoredTiff {
  std::uint32_t width = 0;  // as stored, before orientation
  std::uint32_t height = 0;
  int bits = 32;    // 16 (half) or 32 for float files
  int samples = 3;  // per pixel
  std::uint16_t photometric = PHOTOMETRIC_RGB;
  bool separate = false;
  bool tiled = false;
  std::uint32_t tile_width = 16, tile_length = 16;
  std::uint32_t rows_per_strip = 3;
  std::uint16_t orientation = ORIENTATION_TOPLEFT;
  std::uint16_t compression = COMPRESSION_NONE;
  std::uint16_t predictor = PREDICTOR_NONE;
  std::optional<double> stonits;
  std::string software;
  const char* mode = "w";
};

std::vector<std::uint8_t> make_tiff(const StoredTiff& spec,
                                    const std::function<float(std::uint32_t, std::uint32_t, int)>& value);

// Half-precision bits of an integer 0..2048 (exact).
std::uint16_t half_bits(int value);

// A TIFF written by hand, byte by byte, so that headers libtiff would never
// write (absurd sizes, strips past the end) can be made. Little-endian
// classic TIFF; the IFD follows the 8-byte header, `data` follows the IFD.
struct RawEntry {
  RawEntry(std::uint16_t tag_, std::uint16_t type_, std::vector<std::uint32_t> values_, bool offsets = false)
      : tag(tag_), type(type_), values(std::move(values_)), offset_into_data(offsets) {}
  std::uint16_t tag;
  std::uint16_t type;  // 3 SHORT or 4 LONG
  std::vector<std::uint32_t> values;
  bool offset_into_data = false;  // values are offsets from the start of `data`
};
std::vector<std::uint8_t> raw_tiff(std::vector<RawEntry> entries, const std::vector<std::uint8_t>& data);

// The samples and tags of an integer RGB TIFF, read with libtiff.
struct IntegerTiff {
  std::uint32_t width = 0, height = 0;
  std::uint16_t bits = 0, samples = 0, photometric = 0, compression = 0, predictor = 0, planar = 0;
  std::uint32_t rows_per_strip = 0;
  std::uint32_t strips = 0;
  std::optional<std::string> description, software;
  std::vector<std::uint16_t> transfer;  // first table of TransferFunction
  std::vector<float> white_point, primaries;
  std::vector<std::uint16_t> samples_data;  // row-major, interleaved
  bool big_tiff = false;
};
IntegerTiff read_integer_tiff(const std::filesystem::path& path);

// LogLuv pictures decoded by hand from libtiff's raw strips (TIFFReadRawStrip:
// no codec runs), with the SGILOG run-length scheme and the formulas of
// Ward Larson's "LogLuv encoding for full-gamut, high-dynamic range images"
// (1998): LogL16 Y = 2^((Le + 0.5)/256 - 64); LogLuv32 the same Y and
// u' = (ue + 0.5)/410, v' = (ve + 0.5)/410; LogLuv24 Y = 2^((Le + 0.5)/64 - 12)
// only (its 14-bit chroma index needs a u'v' table libtiff keeps private:
// X and Z are NaN). Values are the file's own (before STONITS).
struct HandDecodedLogLuv {
  std::uint32_t width = 0, height = 0;
  bool luv = false;  // false: LogL, Y only
  std::optional<double> stonits;
  std::vector<double> xyz;  // 3 per pixel, display order (orientation 1 required)
};
HandDecodedLogLuv decode_logluv_by_hand(const std::filesystem::path& path);

}  // namespace wardtone::testing
