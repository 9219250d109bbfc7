// SPDX-License-Identifier: MIT
#pragma once

// A PNG reader for tests, independent of the writer: pixels through libpng's
// read API (which also checks every CRC and the zlib stream), colour chunks
// from a walk over the raw chunk list (so that "present" means the chunk is
// in the file, not that libpng inferred it: libpng reports a gAMA for every
// file with an sRGB chunk).

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace wardtone::test {

struct PngChromaticities {
  // PNG's units of 1e-5, as stored.
  std::int64_t white_x = 0, white_y = 0, red_x = 0, red_y = 0, green_x = 0, green_y = 0, blue_x = 0, blue_y = 0;
  bool operator==(const PngChromaticities&) const = default;
};

struct PngText {
  std::string chunk;  // "tEXt", "zTXt" or "iTXt"
  std::string key;
  std::string value;  // decompressed; UTF-8 for iTXt, Latin-1 bytes otherwise
};

struct DecodedPng {
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  int bit_depth = 0;
  int color_type = 0;  // PNG_COLOR_TYPE_*: 2 is RGB
  int channels = 0;    // samples per pixel
  int interlace = 0;

  // Row-major samples as stored (palette indices for palette images, one
  // sample per entry even below 8 bits), channels interleaved.
  std::vector<std::uint16_t> samples;

  std::vector<std::string> chunk_names;             // in file order, IHDR to IEND
  std::optional<int> srgb_intent;                   // sRGB chunk
  std::optional<std::int64_t> gamma;                // gAMA chunk, 1e-5 units (45455 for sRGB)
  std::optional<PngChromaticities> chromaticities;  // cHRM chunk
  std::vector<PngText> text;

  std::uint16_t sample(std::uint32_t x, std::uint32_t y, int channel) const {
    return samples[(static_cast<std::size_t>(y) * width + x) * static_cast<std::size_t>(channels) +
                   static_cast<std::size_t>(channel)];
  }
  bool has_chunk(const std::string& name) const;
  // The value of the first text chunk with this key.
  std::optional<std::string> text_value(const std::string& key) const;
};

// Throws std::runtime_error when the file cannot be read or is not a valid PNG.
DecodedPng decode_png(const std::filesystem::path& path);

// Where two PNGs differ as pictures (size, depth, pixels, the chunks and
// their order, the colour chunks, the text), "" where they do not. Their
// image data's compressed bytes are left out: igzip does not always write
// the same bytes for the same pixels (docs/PERFORMANCE.md), so PNGs from
// separate processes are compared this way.
std::string picture_difference(const DecodedPng& a, const DecodedPng& b);
DecodedPng decode_png(std::span<const std::uint8_t> bytes);

// The same reader a row at a time, for pictures too large to decode whole in
// a test: memory is a row and libpng's state. Non-interlaced files only;
// throws std::runtime_error like decode_png.
class PngRowReader {
 public:
  explicit PngRowReader(const std::filesystem::path& path);
  PngRowReader(const PngRowReader&) = delete;
  PngRowReader& operator=(const PngRowReader&) = delete;
  ~PngRowReader();

  std::uint32_t width() const { return width_; }
  std::uint32_t height() const { return height_; }
  int bit_depth() const { return bit_depth_; }
  int color_type() const { return color_type_; }
  int channels() const { return channels_; }
  std::size_t row_bytes() const { return row_bytes_; }

  // The next row as stored (16-bit samples big-endian); row_bytes() long.
  void read_row(std::span<std::uint8_t> row);
  // After the last row: reads on to IEND, so that every CRC and the end of
  // the zlib stream are checked.
  void finish();

 private:
  struct State;
  std::unique_ptr<State> state_;
  std::uint32_t width_ = 0, height_ = 0;
  int bit_depth_ = 0, color_type_ = 0, channels_ = 0;
  std::size_t row_bytes_ = 0;
};

}  // namespace wardtone::test
