// SPDX-License-Identifier: MIT
// Internals shared by the OpenEXR sources and their tests; not public API.
#pragma once

#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfIO.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "formats/openexr/exr_open.hpp"
#include "wardtone/core/color.hpp"
#include "wardtone/formats/image.hpp"
#include "wardtone/formats/openexr.hpp"
#include "wardtone/io/byte_sink.hpp"
#include "wardtone/io/input_file.hpp"

namespace wardtone::openexr::detail {

// Limits checked against the headers before the library sizes anything from
// them (it allocates offset tables, line and tile buffers from the windows).
inline constexpr std::int64_t max_side = std::int64_t{1} << 31;
inline constexpr std::int64_t max_pixels = std::int64_t{1} << 40;
// The most raw pixel bytes (every channel, as stored) one byte of file may
// stand for. A black 4096x2048 frame measures 931:1 with ZIP and 11,700:1
// with DWAB, so a tighter bound would refuse real files; this one still
// refuses a few hundred bytes that claim gigapixels.
inline constexpr std::int64_t max_compression_ratio = std::int64_t{1} << 16;
// One decoded chunk (a block of scanlines, or a row of tiles, all channels):
// what the library allocates per line buffer whatever we ask it to read.
inline constexpr std::int64_t max_chunk_bytes = std::int64_t{1} << 30;
// Tiles above this many pixels are refused; real files use 32..1024 a side.
inline constexpr std::int64_t max_tile_pixels = std::int64_t{1} << 26;
inline constexpr int max_tile_side = 1 << 16;

// Rows are decoded in bands of the whole data-window width: 32 rows, or
// whole chunks where a chunk is taller (DWAB's 256 lines, tall tiles), but
// never more than band_bytes (default_band_bytes, exr_open.hpp) unless a
// single row is larger. Bands start on chunk boundaries, so a chunk is
// decoded once a pass where it fits.
inline constexpr std::int64_t band_rows = 32;

// Imf::IStream over an InputFile, so that memory inputs and spooled standard
// input read like files. An exception from the InputFile (an IoError) is kept
// and the library sees an Iex::IoExc instead: the library rewraps or
// swallows exceptions, and the original must reach the user unchanged.
class InputStream final : public Imf::IStream {
 public:
  explicit InputStream(InputFile& input);
  bool read(char c[], int n) override;
  std::uint64_t tellg() override;
  void seekg(std::uint64_t position) override;
  void clear() override {}

  std::exception_ptr take_failure() { return std::exchange(failure_, nullptr); }
  std::uint64_t size() const { return input_.size(); }

 private:
  InputFile& input_;
  std::exception_ptr failure_;
};

// Imf::OStream over a ByteSink (which must be seekable: the offset table is
// written last; the writer checks). Keeps the sink's exceptions as
// InputStream does, which matters most in Imf::OutputFile's destructor,
// which swallows everything.
class OutputStream final : public Imf::OStream {
 public:
  explicit OutputStream(ByteSink& output);
  void write(const char c[], int n) override;
  std::uint64_t tellp() override;
  void seekp(std::uint64_t position) override;

  std::exception_ptr take_failure() { return std::exchange(failure_, nullptr); }

 private:
  ByteSink& output_;
  std::exception_ptr failure_;
};

// "(x0,y0)-(x1,y1)", OpenEXR's inclusive box notation.
std::string describe_box(std::int64_t x0, std::int64_t y0, std::int64_t x1, std::int64_t y1);

// A library message on one line, without the 'image file "NAME". ' the
// library puts in front (the subject names the file already).
std::string tidy_message(std::string_view message, const std::string& file_name);

// To be called in a catch block around library calls: rethrows the stream's
// own failure if there is one, a wardtone::Error as it is, bad_alloc as
// LimitExceeded, and anything else as CorruptInput (reading) or IoError
// (writing), "CONTEXT: message", naming `subject`.
enum class Direction { reading, writing };
[[noreturn]] void rethrow_translated(const std::string& subject, std::string_view context, std::exception_ptr failure,
                                     Direction direction);

// The file's headers, read with the library's own attribute parser but
// before any of its file classes: they size tables from these headers.
struct FileHeaders {
  int version = 0;
  std::vector<Imf::Header> parts;
};
FileHeaders read_headers(InputStream& stream, const std::string& subject);

// One line per part for ImageInfo::layout: its name, type, size and
// channels, the part and channels read marked (exr_layout.cpp).
struct ChannelChoice;
std::vector<std::string> describe_layout(const FileHeaders& headers, int part_read, const ChannelChoice& choice);

// Deep parts and unknown types are `unsupported`.
enum class PartKind { scanline, tiled, unsupported };
PartKind part_kind(const Imf::Header& header, int version);

// Which channels make the colour of a part (openexr.hpp tells the rules).
enum class ColourMode { rgb, luminance, luminance_chroma };
struct ChannelChoice {
  ColourMode mode = ColourMode::rgb;
  // rgb: the R, G, B channel names, "" for one that is missing (read as 0).
  // luminance: names[0] only.
  std::array<std::string, 3> names;
  std::string layer;  // luminance_chroma: RgbaInputFile's layer name, "" for none
  std::vector<std::string> warnings;
};
// `layer` non-empty: only channels named LAYER.R, LAYER.G, ... count.
std::optional<ChannelChoice> choose_channels(const Imf::Header& header, const std::string& layer = {});

// The layers that hold colour channels (the names before ".R", ".G", ".B"
// or ".Y"), sorted: what --layer may name.
std::vector<std::string> colour_layers(const Imf::Header& header);

// Index of the part to read (ReaderSettings::part, with ReaderSettings::layer
// for its channels); throws InvalidSetting or Unsupported when there is none.
int choose_part(const FileHeaders& headers, const std::string& requested, const std::string& subject,
                const std::string& layer = {});

// Throws LimitExceeded or CorruptInput when the chosen part's windows, tiles
// or chunks break the limits above or cannot fit in a file of `file_size`
// bytes, or when the offset tables of all parts together cannot.
void check_limits(const FileHeaders& headers, int part, std::uint64_t file_size, const std::string& subject);

// Scanlines per chunk of a scanline part (1 to 256 by compression), or the
// tile height of a tiled one.
int chunk_lines(const Imf::Header& header, PartKind kind);

// The chromaticities as wardtone primaries: known sets exactly, others at
// the shortest decimal spelling of each float.
Primaries to_primaries(const Imf::Header& header);

// Shortest decimal spelling of a float attribute value: 0.62955 rather than
// 0.62954998016357422, which is what the writer of the file meant.
double decimal_value(float value);

}  // namespace wardtone::openexr::detail
