// SPDX-License-Identifier: MIT
#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "formats/display_order_spool.hpp"
#include "formats/row_band.hpp"
#include "formats/tiff/tiff_client.hpp"
#include "formats/tiff/tiff_detail.hpp"
#include "memory/page_buffer.hpp"
#include "parallel/parallel_for.hpp"
#include "wardtone/core/errors.hpp"
#include "wardtone/formats/tiff.hpp"

namespace wardtone::tiff {
namespace {

using detail::Handle;

constexpr std::int64_t max_dimension = std::int64_t{1} << 31;
constexpr std::int64_t max_pixels = std::int64_t{1} << 40;

// Decoded chunks this reader or libtiff's LogLuv codec allocates whole
// (a tile; LogLuv's strip translation buffer).
constexpr std::uint64_t max_chunk_bytes = std::uint64_t{256} << 20;

// Bands of fewer pixels than this are decoded on the calling thread: on a
// smaller picture, starting oneTBB's worker and opening its handle cost more
// than the strips' decoding saves (a 333 x 225 LogLuv picture took 2 ms
// longer).
constexpr std::int64_t min_parallel_pixels = std::int64_t{1} << 17;

// More samples than any real picture carries; bounds the size arithmetic.
constexpr int max_samples_per_pixel = 64;

enum class SampleKind { float32, float16 };

// How the stored samples map onto display pixels.
struct Layout {
  SampleKind kind = SampleKind::float32;
  std::size_t sample_bytes = 4;
  std::size_t samples_per_pixel = 3;  // stored, per pixel (contiguous) or planes (separate)
  bool grey = false;                  // one channel, delivered in all three
  bool separate = false;
  bool tiled = false;
  std::int64_t file_width = 0, file_height = 0;
  std::int64_t tile_width = 0, tile_length = 0;
  std::int64_t rows_per_strip = 0;
  std::size_t chunk_bytes = 0;  // one decoded tile, or one decoded row of strips
  std::size_t tile_row_bytes = 0;
  int orientation = ORIENTATION_TOPLEFT;
  bool logluv_floats = false;  // LogLuv or LogL, which every handle must ask libtiff to decode to floats
  std::uint16_t compression = COMPRESSION_NONE;

  bool transposed() const { return orientation >= ORIENTATION_LEFTTOP; }
  // Bytes between pixels of one plane in a decoded row.
  std::size_t step_bytes() const { return separate ? sample_bytes : sample_bytes * samples_per_pixel; }
  // Planes to decode; for contiguous data, the single interleaved one.
  std::size_t planes_needed() const { return separate ? (grey ? 1 : 3) : 1; }
};

// Where a file pixel lands: display (x, y) of file (column, row), and the
// display step for the next file column. TIFF 6.0's Orientation says which
// visual side the file's row 0 and column 0 lie on.
struct Placement {
  std::int64_t x, y, dx, dy;
};

Placement place(const Layout& layout, std::int64_t column, std::int64_t row) {
  const std::int64_t last_column = layout.file_width - 1, last_row = layout.file_height - 1;
  switch (layout.orientation) {
    case ORIENTATION_TOPRIGHT:
      return {last_column - column, row, -1, 0};
    case ORIENTATION_BOTRIGHT:
      return {last_column - column, last_row - row, -1, 0};
    case ORIENTATION_BOTLEFT:
      return {column, last_row - row, 1, 0};
    case ORIENTATION_LEFTTOP:
      return {row, column, 0, 1};
    case ORIENTATION_RIGHTTOP:
      return {last_row - row, column, 0, 1};
    case ORIENTATION_RIGHTBOT:
      return {last_row - row, last_column - column, 0, -1};
    case ORIENTATION_LEFTBOT:
      return {row, last_column - column, 0, -1};
    default:
      return {column, row, 1, 0};
  }
}

// The file rectangle [c0, c1) x [r0, r1) holding display rows [first, last).
struct FileRegion {
  std::int64_t c0, c1, r0, r1;
};

FileRegion region_for(const Layout& layout, std::int64_t first, std::int64_t last) {
  const std::int64_t width = layout.file_width, height = layout.file_height;
  switch (layout.orientation) {
    case ORIENTATION_BOTRIGHT:
    case ORIENTATION_BOTLEFT:
      return {0, width, height - last, height - first};
    case ORIENTATION_LEFTTOP:
    case ORIENTATION_RIGHTTOP:
      return {first, last, 0, height};
    case ORIENTATION_RIGHTBOT:
    case ORIENTATION_LEFTBOT:
      return {width - last, width - first, 0, height};
    default:
      return {0, width, first, last};
  }
}

float half_to_float(std::uint16_t half) {
  const std::uint32_t sign = static_cast<std::uint32_t>(half & 0x8000u) << 16;
  const std::uint32_t exponent = (half >> 10) & 0x1fu;
  const std::uint32_t mantissa = half & 0x3ffu;
  if (exponent == 0) {
    // Zero or subnormal: mantissa * 2^-24, exact in float.
    const float magnitude = static_cast<float>(mantissa) * 0x1p-24f;
    return sign != 0 ? -magnitude : magnitude;
  }
  // Infinity and NaN keep their payload; normal numbers rebias 15 -> 127.
  const std::uint32_t bits =
      exponent == 0x1f ? sign | 0x7f800000u | (mantissa << 13) : sign | ((exponent + 112) << 23) | (mantissa << 13);
  return std::bit_cast<float>(bits);
}

// Converts `count` samples `source_step` bytes apart into floats
// `target_step` apart; grey samples fill all three channels.
template <SampleKind Kind>
void put_samples(const unsigned char* source, std::size_t source_step, float* target, std::ptrdiff_t target_step,
                 std::int64_t count, bool grey) {
  for (std::int64_t i = 0; i < count; ++i, source += source_step, target += target_step) {
    float value;
    if constexpr (Kind == SampleKind::float32) {
      std::memcpy(&value, source, sizeof value);
    } else {
      std::uint16_t half;
      std::memcpy(&half, source, sizeof half);
      value = half_to_float(half);
    }
    target[0] = value;
    if (grey) target[1] = target[2] = value;
  }
}

std::string photometric_name(int photometric) {
  switch (photometric) {
    case PHOTOMETRIC_MINISWHITE:
      return "MinIsWhite greyscale";
    case PHOTOMETRIC_MINISBLACK:
      return "greyscale";
    case PHOTOMETRIC_RGB:
      return "RGB";
    case PHOTOMETRIC_PALETTE:
      return "palette-colour";
    case PHOTOMETRIC_MASK:
      return "transparency mask";
    case PHOTOMETRIC_SEPARATED:
      return "CMYK (separated)";
    case PHOTOMETRIC_YCBCR:
      return "YCbCr";
    case PHOTOMETRIC_CIELAB:
      return "CIE L*a*b*";
    case PHOTOMETRIC_ICCLAB:
      return "ICC L*a*b*";
    case PHOTOMETRIC_ITULAB:
      return "ITU L*a*b*";
    case PHOTOMETRIC_CFA:
      return "colour-filter-array (raw)";
    case PHOTOMETRIC_LOGL:
      return "LogL";
    case PHOTOMETRIC_LOGLUV:
      return "LogLuv";
    default:
      return "photometric " + std::to_string(photometric);
  }
}

std::string compression_name(int compression) {
  switch (compression) {
    case COMPRESSION_NONE:
      return "no compression";
    case COMPRESSION_PACKBITS:
      return "PackBits";
    case COMPRESSION_LZW:
      return "LZW";
    case COMPRESSION_ADOBE_DEFLATE:
    case COMPRESSION_DEFLATE:
      return "Deflate";
    case COMPRESSION_SGILOG:
      return "SGILOG";
    case COMPRESSION_SGILOG24:
      return "SGILOG24";
    case COMPRESSION_LZMA:
      return "LZMA";
    case COMPRESSION_ZSTD:
      return "Zstandard";
    case COMPRESSION_JPEG:
      return "JPEG";
    default:
      return "compression " + std::to_string(compression);
  }
}

// The most any stream of this codec expands, output over input bytes,
// rounded up generously: a header claiming more than the stored bytes can
// decode to is refused before anything is decoded.
double max_expansion(int compression) {
  switch (compression) {
    case COMPRESSION_NONE:
    case COMPRESSION_SGILOG24:
      return 1.0;  // both store samples as they are
    case COMPRESSION_PACKBITS:
    case COMPRESSION_SGILOG:
      return 128.0;  // a 2-byte run gives at most 129 bytes
    case COMPRESSION_ADOBE_DEFLATE:
    case COMPRESSION_DEFLATE:
      return 1100.0;  // zlib's bound is 1032:1
    case COMPRESSION_LZW:
      return 4096.0;  // about 1400:1 before each table reset
    default:
      return 65536.0;  // Zstandard's RLE blocks reach about 32768:1
  }
}

struct Opened {
  Layout layout;
  ImageInfo info;
};

// LogLuv and LogL as CIE XYZ (or Y) in 32-bit floats: the reader's handle
// and every thread's own must ask for them.
void ask_for_floats(Handle& handle) {
  handle.state().clear_error();
  if (TIFFSetField(handle.get(), TIFFTAG_SGILOGDATAFMT, SGILOGDATAFMT_FLOAT) != 1)
    handle.fail("libtiff refused float output for LogLuv");
}

// Reads the first directory's tags, decides whether this is an HDR TIFF
// wardtone reads, and checks the claimed picture against the file.
class HeaderReader {
 public:
  HeaderReader(Handle& handle, InputFile& input) : handle_(handle), tiff_(handle.get()), input_(input) {}

  Opened read() {
    Handle::Scope scope(handle_);
    Opened opened;
    Layout& layout = opened.layout;
    ImageInfo& info = opened.info;

    const auto compression = defaulted16(TIFFTAG_COMPRESSION);
    std::uint16_t photometric = 0;
    if (TIFFGetField(tiff_, TIFFTAG_PHOTOMETRIC, &photometric) != 1) {
      // Required by TIFF 6.0, yet missing from some writers' files; the
      // sample count then tells the colour model as libtiff itself guesses.
      const bool rgb = defaulted16(TIFFTAG_SAMPLESPERPIXEL) >= 3;
      photometric = rgb ? PHOTOMETRIC_RGB : PHOTOMETRIC_MINISBLACK;
      info.warnings.push_back(std::string("no PhotometricInterpretation tag: taken as ") + (rgb ? "RGB" : "greyscale"));
    }
    const auto planar = defaulted16(TIFFTAG_PLANARCONFIG);
    layout.separate = planar == PLANARCONFIG_SEPARATE;

    if (photometric == PHOTOMETRIC_LOGLUV || photometric == PHOTOMETRIC_LOGL) {
      read_logluv(photometric, compression, layout, info);
    } else if (compression == COMPRESSION_SGILOG || compression == COMPRESSION_SGILOG24) {
      throw Unsupported(input_.name(), "SGILOG compression with " + photometric_name(photometric) +
                                           " samples; LogLuv TIFF needs photometric LogLuv or LogL");
    } else {
      read_float(photometric, layout, info);
    }
    if (TIFFIsCODECConfigured(compression) == 0) {
      const std::string name = compression_name(compression);
      const std::string code = "TIFF compression " + std::to_string(compression);
      throw Unsupported(input_.name(), (name.starts_with("compression ") ? code : name + " (" + code + ")") +
                                           " is not available in this build of libtiff");
    }

    layout.compression = compression;
    read_geometry(compression, layout);
    if (std::string warning = unusable_orientation(); !warning.empty()) info.warnings.push_back(warning);
    check_storage(compression, photometric, layout);

    const bool swap = layout.transposed();
    info.width = swap ? layout.file_height : layout.file_width;
    info.height = swap ? layout.file_width : layout.file_height;
    char* software = nullptr;
    if (TIFFGetField(tiff_, TIFFTAG_SOFTWARE, &software) == 1 && software != nullptr)
      info.software = detail::one_line(software, 1000);
    // Private tags (Photoshop's, GDAL's, ...) are normal, not oddities.
    for (const auto& warning : handle_.state().warnings)
      if (warning.find("Unknown field with tag") == std::string::npos) info.warnings.push_back("TIFF: " + warning);
    return opened;
  }

 private:
  [[noreturn]] void fail(const std::string& message) const { throw CorruptInput(input_.name(), message); }

  std::uint16_t defaulted16(ttag_t tag) const {
    std::uint16_t value = 0;
    if (TIFFGetFieldDefaulted(tiff_, tag, &value) != 1) return 0;
    return value;
  }

  // libtiff refuses an Orientation outside TIFF 6.0's 1..8 (0, 9, 65535):
  // the tag then reads as unset, and the picture as orientation 1. That
  // stays so, but said: the value is read from the directory entry itself,
  // since libtiff keeps nothing of it. Empty when there is nothing to say.
  std::string unusable_orientation() const {
    std::uint16_t value = 0;
    if (TIFFGetField(tiff_, TIFFTAG_ORIENTATION, &value) == 1) return {};  // set, so 1..8
    const bool big = TIFFIsBigTIFF(tiff_) != 0, big_endian = TIFFIsBigEndian(tiff_) != 0;
    const std::uint64_t saved = input_.position();
    // Unsigned of `bytes` bytes at `offset` in the file's byte order; false past the end.
    auto read_unsigned = [&](std::uint64_t offset, unsigned bytes, std::uint64_t& result) {
      unsigned char buffer[8];
      if (offset > input_.size() || bytes > input_.size() - offset) return false;
      input_.seek(offset);
      if (input_.read(buffer, bytes) != bytes) return false;
      result = 0;
      for (unsigned i = 0; i < bytes; ++i)
        result |= static_cast<std::uint64_t>(buffer[big_endian ? bytes - 1 - i : i]) << (8 * i);
      return true;
    };
    std::string warning;
    const std::uint64_t directory = TIFFCurrentDirOffset(tiff_);
    const unsigned count_bytes = big ? 8 : 2, entry_bytes = big ? 20 : 12, value_at = big ? 12 : 8;
    std::uint64_t entries = 0;
    if (read_unsigned(directory, count_bytes, entries)) {
      for (std::uint64_t i = 0; i < std::min<std::uint64_t>(entries, 0xFFFF); ++i) {
        const std::uint64_t entry = directory + count_bytes + i * entry_bytes;
        std::uint64_t tag = 0, type = 0, stored = 0;
        if (!read_unsigned(entry, 2, tag)) break;
        if (tag != TIFFTAG_ORIENTATION) continue;
        if (!read_unsigned(entry + 2, 2, type)) break;
        // SHORT as TIFF 6.0 has it; LONG and LONG8 as some writers store it.
        const unsigned bytes = type == TIFF_SHORT ? 2 : type == TIFF_LONG ? 4 : type == TIFF_LONG8 ? 8 : 0;
        const bool read = bytes != 0 && read_unsigned(entry + value_at, bytes, stored);
        warning = "Orientation " + (read ? std::to_string(stored) : "of TIFF type " + std::to_string(type)) +
                  " is not one of TIFF 6.0's 1 to 8; read as 1 (rows top to bottom, columns left to right)";
        break;
      }
    }
    input_.seek(saved);
    return warning;
  }

  void read_logluv(std::uint16_t photometric, std::uint16_t compression, Layout& layout, ImageInfo& info) {
    const bool luv = photometric == PHOTOMETRIC_LOGLUV;
    if (compression != COMPRESSION_SGILOG && !(luv && compression == COMPRESSION_SGILOG24))
      fail(std::string(luv ? "LogLuv" : "LogL") + " samples with compression " + std::to_string(compression) +
           "; they are defined only for SGILOG" + (luv ? " and SGILOG24" : ""));
    if (layout.separate)
      throw Unsupported(input_.name(), "LogLuv TIFF with separate planes: libtiff decodes LogLuv pixels whole");
    const auto samples = defaulted16(TIFFTAG_SAMPLESPERPIXEL);
    if (samples != (luv ? 3 : 1))
      fail(std::string(luv ? "LogLuv" : "LogL") + " with " + std::to_string(samples) + " samples per pixel, not " +
           (luv ? "3" : "1"));
    ask_for_floats(handle_);
    layout.logluv_floats = true;

    layout.kind = SampleKind::float32;
    layout.sample_bytes = 4;
    layout.samples_per_pixel = samples;
    layout.grey = !luv;
    // (Y, Y, Y) with sRGB primaries is neutral grey of luminance Y.
    info.format = luv ? "tiff-logluv" : "tiff-logl";
    info.layout = {luv ? "channels L u v, SGI LogLuv, decoded to CIE XYZ" : "channel L, SGI LogL"};
    info.primaries = luv ? xyz_primaries : srgb_primaries;

    double stonits = 0.0;
    info.absolute = false;
    info.to_absolute = {1.0, 1.0, 1.0};
    if (TIFFGetField(tiff_, TIFFTAG_STONITS, &stonits) == 1) {
      if (std::isfinite(stonits) && stonits > 0.0) {
        info.absolute = true;
        info.to_absolute = {stonits, stonits, stonits};
      } else {
        info.warnings.push_back("unusable STONITS " + std::to_string(stonits) + ": the units are unknown");
      }
    }
  }

  void read_float(std::uint16_t photometric, Layout& layout, ImageInfo& info) {
    const auto bits = defaulted16(TIFFTAG_BITSPERSAMPLE);
    const auto format = defaulted16(TIFFTAG_SAMPLEFORMAT);
    const auto samples = defaulted16(TIFFTAG_SAMPLESPERPIXEL);
    const std::string what = photometric_name(photometric);
    if (format != SAMPLEFORMAT_IEEEFP) {
      std::string kind = photometric == PHOTOMETRIC_RGB || photometric == PHOTOMETRIC_MINISBLACK ? "" : what + " ";
      std::string sign = format == SAMPLEFORMAT_INT ? " signed" : "";
      throw Unsupported(input_.name(), std::to_string(bits) + "-bit" + sign + " integer " + kind +
                                           "TIFF is a display image, not HDR; wardtone reads LogLuv, LogL and "
                                           "float/half TIFF");
    }
    if (bits != 16 && bits != 32)
      throw Unsupported(input_.name(), std::to_string(bits) + "-bit float TIFF" +
                                           (bits == 64 ? " (double precision)" : "") +
                                           "; wardtone reads 16-bit (half) and 32-bit float TIFF");
    if (samples < 1 || samples > max_samples_per_pixel)
      throw Unsupported(input_.name(), "float TIFF with " + std::to_string(samples) + " samples per pixel");
    if (photometric == PHOTOMETRIC_RGB) {
      if (samples < 3) fail("RGB with " + std::to_string(samples) + " samples per pixel");
      layout.grey = false;
    } else if (photometric == PHOTOMETRIC_MINISBLACK) {
      layout.grey = true;
    } else {
      throw Unsupported(input_.name(),
                        "float TIFF in " + what + "; wardtone reads float RGB and greyscale (MinIsBlack)");
    }
    layout.kind = bits == 32 ? SampleKind::float32 : SampleKind::float16;
    layout.sample_bytes = bits / 8;
    layout.samples_per_pixel = samples;
    info.format = bits == 32 ? "tiff-float" : "tiff-half";
    info.layout = {std::to_string(samples) + (samples == 1 ? " sample" : " samples") + " a pixel (" +
                   (layout.grey ? "grey, the first read" : "R G B read") + "), " + std::to_string(bits) +
                   "-bit float, " + (layout.separate ? "separate planes" : "interleaved")};
    info.primaries = srgb_primaries;
    info.absolute = false;
    info.to_absolute = {1.0, 1.0, 1.0};
  }

  void read_geometry(std::uint16_t compression, Layout& layout) {
    std::uint32_t width = 0, height = 0;
    TIFFGetField(tiff_, TIFFTAG_IMAGEWIDTH, &width);
    TIFFGetField(tiff_, TIFFTAG_IMAGELENGTH, &height);
    layout.file_width = width;
    layout.file_height = height;
    const std::string size = std::to_string(width) + " x " + std::to_string(height);
    if (width == 0 || height == 0) fail("a " + size + " picture: no pixels");
    if (layout.file_width > max_dimension || layout.file_height > max_dimension)
      throw LimitExceeded(input_.name(), "a " + size + " picture: more than 2^31 pixels per side");
    if (layout.file_width * layout.file_height > max_pixels)
      throw LimitExceeded(input_.name(), "a " + size + " picture: more than 2^40 pixels");

    const auto orientation = defaulted16(TIFFTAG_ORIENTATION);
    layout.orientation =
        orientation >= ORIENTATION_TOPLEFT && orientation <= ORIENTATION_LEFTBOT ? orientation : ORIENTATION_TOPLEFT;

    layout.tiled = TIFFIsTiled(tiff_) != 0;
    if (layout.tiled) {
      std::uint32_t tile_width = 0, tile_length = 0;
      TIFFGetField(tiff_, TIFFTAG_TILEWIDTH, &tile_width);
      TIFFGetField(tiff_, TIFFTAG_TILELENGTH, &tile_length);
      if (tile_width == 0 || tile_length == 0)
        fail("tiles of " + std::to_string(tile_width) + " x " + std::to_string(tile_length) + " pixels");
      layout.tile_width = tile_width;
      layout.tile_length = tile_length;
      const auto tile_bytes = static_cast<std::uint64_t>(TIFFTileSize64(tiff_));
      check_chunk("a tile", tile_bytes);
      layout.chunk_bytes = static_cast<std::size_t>(tile_bytes);
      layout.tile_row_bytes = static_cast<std::size_t>(TIFFTileRowSize64(tiff_));
    } else {
      std::uint32_t rows = 0;
      TIFFGetFieldDefaulted(tiff_, TIFFTAG_ROWSPERSTRIP, &rows);
      layout.rows_per_strip = std::clamp<std::int64_t>(rows, 1, layout.file_height);
      // LogLuv's codec holds one decoded strip of 32-bit codes.
      if (compression == COMPRESSION_SGILOG || compression == COMPRESSION_SGILOG24)
        check_chunk("a LogLuv strip", static_cast<std::uint64_t>(layout.file_width * layout.rows_per_strip) * 4);
      // Strips are read row by row: one decoded row is held.
      layout.chunk_bytes = static_cast<std::size_t>(TIFFScanlineSize64(tiff_));
      if (layout.chunk_bytes == 0) handle_.fail("no usable row size");
    }
  }

  void check_chunk(const std::string& what, std::uint64_t bytes) const {
    if (bytes == 0) handle_.fail("the size of " + what + " is unusable");
    if (bytes > max_chunk_bytes)
      throw LimitExceeded(input_.name(),
                          what + " of " + std::to_string(bytes >> 20) + " MiB decoded: more than the 256 MiB allowed");
  }

  // Every strip or tile must lie inside the file, and all of them together
  // must be able to decode to the claimed picture.
  void check_storage(std::uint16_t compression, std::uint16_t photometric, const Layout& layout) const {
    const std::uint64_t file_size = input_.size();
    const std::uint32_t chunks = layout.tiled ? TIFFNumberOfTiles(tiff_) : TIFFNumberOfStrips(tiff_);
    const char* noun = layout.tiled ? "tile" : "strip";
    if (chunks == 0) fail(std::string("no ") + noun + "s");
    std::uint64_t stored = 0;
    for (std::uint32_t chunk = 0; chunk < chunks; ++chunk) {
      const std::uint64_t offset = TIFFGetStrileOffset(tiff_, chunk);
      const std::uint64_t bytes = TIFFGetStrileByteCount(tiff_, chunk);
      if (offset > file_size || bytes > file_size - offset)
        fail("truncated: " + std::string(noun) + " " + std::to_string(chunk + 1) + " of " + std::to_string(chunks) +
             " lies at bytes " + std::to_string(offset) + " to " + std::to_string(offset + bytes) + ", the file has " +
             std::to_string(file_size));
      stored += bytes;
    }

    // Stored bits per pixel, as the file holds them (LogLuv's float output
    // is libtiff's, not the file's).
    double bits_per_pixel = 0.0;
    if (photometric == PHOTOMETRIC_LOGL) {
      bits_per_pixel = 16;
    } else if (photometric == PHOTOMETRIC_LOGLUV) {
      bits_per_pixel = compression == COMPRESSION_SGILOG24 ? 24 : 32;
    } else {
      bits_per_pixel = static_cast<double>(layout.sample_bytes * 8 * layout.samples_per_pixel);
    }
    double columns = static_cast<double>(layout.file_width), rows = static_cast<double>(layout.file_height);
    if (layout.tiled) {
      // Tiles are stored whole at the right and bottom edges.
      columns = std::ceil(columns / static_cast<double>(layout.tile_width)) * static_cast<double>(layout.tile_width);
      rows = std::ceil(rows / static_cast<double>(layout.tile_length)) * static_cast<double>(layout.tile_length);
    }
    const double raw = columns * rows * bits_per_pixel / 8.0;
    const double expansion = max_expansion(compression);
    if (static_cast<double>(stored) * expansion < raw) {
      const std::string size = std::to_string(layout.file_width) + " x " + std::to_string(layout.file_height);
      fail("truncated or corrupt: the header claims a " + size + " picture (" + std::to_string(std::llround(raw)) +
           " bytes of samples), but its " + noun + "s hold only " + std::to_string(stored) + " of the file's " +
           std::to_string(file_size) + " bytes, and " + compression_name(compression) + " expands at most " +
           std::to_string(std::llround(expansion)) + " times");
    }
  }

  Handle& handle_;
  TIFF* tiff_;
  InputFile& input_;
};

// Where scatter() puts pixels: display pixel (x, y) at
// data + ((y - y0) * stride + (x - x0)) * 3.
struct Target {
  float* data;
  std::int64_t stride, x0, y0;
};

// Rows of orientation 1 and 2 in contiguous strips come straight from
// TIFFReadScanline. Orientations 3 and 4, tiles and planes are assembled
// band by band: each band of display rows decodes the strips or tiles of
// its file region only, so memory stays at one band whatever the picture.
// The transposed orientations (5 to 8) store display columns as file rows:
// a band would need every strip, so the file is decoded once, a block of
// file rows at a time, into a display-order spool that every pass reads; so
// is a bottom-up or separate-plane file whose strips span more than a band.
class TiffReader final : public ImageReader {
 public:
  TiffReader(std::unique_ptr<InputFile> input, Handle handle, Opened opened, std::size_t band_bytes,
             std::size_t memory_budget)
      : input_(std::move(input)),
        handle_(std::move(handle)),
        layout_(opened.layout),
        info_(std::move(opened.info)),
        band_bytes_(band_bytes) {
    row_floats_ = static_cast<std::size_t>(info_.width) * 3;
    // Bands come from the file out of its row order where it is stored
    // bottom-up, and a plane at a time where planes are separate; a strip
    // that spans bands would then be decoded again from its start for each
    // band (codecs cannot skip rows), so such a file is decoded once into
    // the spool, as the transposed orientations are.
    const bool top_down = layout_.orientation == ORIENTATION_TOPLEFT || layout_.orientation == ORIENTATION_TOPRIGHT;
    const std::int64_t band_rows = std::clamp<std::int64_t>(
        static_cast<std::int64_t>(band_bytes / (row_floats_ * sizeof(float))), 1, std::max<std::int64_t>(info_.height, 1));
    spooled_ = layout_.transposed() ||
               (!layout_.tiled && (layout_.separate || !top_down) && layout_.rows_per_strip > band_rows);
    banded_ = !spooled_ && (layout_.tiled || layout_.separate || !top_down);
    chunk_.resize(layout_.chunk_bytes);
    strips_in_parallel_ = !spooled_ && !banded_;
    // Decoded rows are kept for the later passes where decoding costs
    // (every codec but stored strips) and the picture fits the budget. The
    // spooled layouts are decoded once already, and a banded one that fits
    // the budget fits its band, which serves every pass. Without the memory
    // the picture is decoded in every pass, as above the budget.
    const std::uint64_t kept_bytes = static_cast<std::uint64_t>(info_.height) * row_floats_ * sizeof(float);
    if (strips_in_parallel_ && layout_.compression != COMPRESSION_NONE && kept_bytes <= memory_budget) {
      try {
        kept_.reset(static_cast<std::size_t>(kept_bytes / sizeof(float)));
      } catch (const std::bad_alloc&) {
      }
    }
    if (banded_)
      band_ = Band::for_bytes(band_bytes, info_.height, row_floats_,
                              layout_.tiled ? layout_.tile_length : layout_.rows_per_strip);
  }

  const ImageInfo& info() const override { return info_; }

  void read_row(std::span<float> row) override {
    if (row.size() != row_floats_) throw std::invalid_argument("read_row: the row needs width * 3 floats");
    if (next_row_ >= info_.height) throw std::logic_error("read_row: past the last row of " + input_->name());
    if (read_kept(row)) return;
    if (spooled_) {
      if (!spool_filled_) fill_spool();
      spool_.get(next_row_, {reinterpret_cast<unsigned char*>(row.data()), row.size_bytes()});
    } else if (banded_) {
      if (!band_.holds(next_row_)) fill_band(next_row_);
      std::ranges::copy(band_.row(next_row_), row.begin());
    } else {
      Handle::Scope scope(handle_);
      read_scanline(next_row_, 0);
      scatter(chunk_.data(), next_row_, 0, layout_.file_width, 0, {row.data(), info_.width, 0, next_row_});
    }
    keep(row);
    ++next_row_;
  }

  // Orientations 1 and 2 in contiguous strips of a few rows: a band's
  // strips are decoded on every thread (LogLuv decodes at a tenth of the
  // speed of Radiance's RLE), each thread's handle row by row as the
  // reader's own would. Anything else, and any failure, goes row by row
  // through the reader's own handle, which names the row and gives
  // libtiff's message as it always has; after a failure the reader stays
  // with that.
  void read_rows(std::span<float> rows) override {
    if (rows.size() % row_floats_ != 0)
      throw std::invalid_argument("read_rows: the band needs a whole number of rows of width * 3 floats");
    auto count = static_cast<std::int64_t>(rows.size() / row_floats_);
    if (next_row_ + count > info_.height) return ImageReader::read_rows(rows);
    // The rows already kept, then the rest.
    if (const std::int64_t kept = std::min(count, kept_rows_ - next_row_); kept > 0) {
      read_kept(rows.first(static_cast<std::size_t>(kept) * row_floats_));
      rows = rows.subspan(static_cast<std::size_t>(kept) * row_floats_);
      count -= kept;
      if (count == 0) return;
    }
    // A short last band takes the strip kept for it rather than decode it again.
    const bool strip_kept = carried_strip_ >= 0 && carried_strip_ == next_row_ / layout_.rows_per_strip;
    if (!strips_in_parallel_ || parallel::usable_threads() <= 1 ||
        (!strip_kept && (count < 2 * layout_.rows_per_strip || count * info_.width < min_parallel_pixels)))
      return ImageReader::read_rows(rows);
    try {
      decode_strips_in_parallel(rows, count);
    } catch (...) {
      strips_in_parallel_ = false;
      carried_strip_ = -1;
      strip_decoders_.clear();
      return ImageReader::read_rows(rows);
    }
    keep(rows);
    next_row_ += count;
    // Each thread's handle holds a descriptor and the strips' directory:
    // given back at the end of every pass, not kept for the reader's life.
    if (next_row_ == info_.height) strip_decoders_.clear();
  }

  std::int64_t decoded_scanlines() const { return decoded_scanlines_; }
  bool keeps_decoded_rows() const { return kept_.size() > 0; }
  std::int64_t scanlines_decoded_in_parallel() const { return scanlines_decoded_in_parallel_; }

  void restart() override {
    // libtiff restarts a strip's decoder when rows go back; a band holding
    // the top row stays valid, so a picture within one band decodes once.
    next_row_ = 0;
  }

 private:
  // Most codecs cannot skip rows (libtiff's "does not support random
  // access"): a row other than the next one is reached by decoding forward
  // from the start of its strip, or from the current row when that is on
  // the way.
  void read_scanline(std::int64_t file_row, std::size_t plane) {
    std::int64_t row = file_row - file_row % layout_.rows_per_strip;
    if (plane == next_plane_ && next_scanline_ > row && next_scanline_ <= file_row) row = next_scanline_;
    for (; row <= file_row; ++row) {
      handle_.state().clear_error();
      next_scanline_ = -1;  // unknown should decoding fail
      ++decoded_scanlines_;
      if (TIFFReadScanline(handle_.get(), chunk_.data(), static_cast<std::uint32_t>(row),
                           static_cast<std::uint16_t>(plane)) < 0)
        handle_.fail("cannot decode file row " + std::to_string(row + 1) + " of " +
                     std::to_string(layout_.file_height));
      next_plane_ = plane;
      next_scanline_ = row + 1;
    }
  }

  void read_tile(std::int64_t column, std::int64_t row, std::size_t plane) {
    handle_.state().clear_error();
    TIFF* tiff = handle_.get();
    const std::uint32_t tile = TIFFComputeTile(tiff, static_cast<std::uint32_t>(column),
                                               static_cast<std::uint32_t>(row), 0, static_cast<std::uint16_t>(plane));
    if (TIFFReadEncodedTile(tiff, tile, chunk_.data(), static_cast<tmsize_t>(chunk_.size())) < 0)
      handle_.fail("cannot decode the tile at column " + std::to_string(column) + ", row " + std::to_string(row));
  }

  // Places file row `row`, columns [c0, c1), of `plane` (decoded bytes from
  // column c0 at `source`) at `target`.
  void scatter(const unsigned char* source, std::int64_t row, std::int64_t c0, std::int64_t c1, std::size_t plane,
               const Target& target) const {
    const Placement at = place(layout_, c0, row);
    const auto stride = static_cast<std::ptrdiff_t>(target.stride);
    float* out = target.data + ((at.y - target.y0) * stride + (at.x - target.x0)) * 3;
    const std::ptrdiff_t step = (at.dy * stride + at.dx) * 3;
    const std::size_t source_step = layout_.step_bytes();
    const std::int64_t count = c1 - c0;
    const auto put =
        layout_.kind == SampleKind::float32 ? put_samples<SampleKind::float32> : put_samples<SampleKind::float16>;
    if (layout_.separate) {
      put(source, source_step, out + plane, step, count, layout_.grey);
    } else {
      for (std::size_t channel = 0; channel < (layout_.grey ? 1u : 3u); ++channel)
        put(source + channel * layout_.sample_bytes, source_step, out + channel, step, count, layout_.grey);
    }
  }

  // Rows from next_row_ that an earlier read kept: copied out, the reader
  // moved past them. False, and nothing read, when they are not all kept.
  bool read_kept(std::span<float> rows) {
    const auto count = static_cast<std::int64_t>(rows.size() / row_floats_);
    if (count == 0 || next_row_ + count > kept_rows_) return false;
    std::memcpy(rows.data(), kept_.data() + static_cast<std::size_t>(next_row_) * row_floats_, rows.size_bytes());
    next_row_ += count;
    return true;
  }

  // The rows just read from next_row_ on, kept where they continue the rows
  // kept from the top (a pass restarted part way reads them again).
  void keep(std::span<const float> rows) {
    if (kept_.size() == 0 || rows.empty() || next_row_ > kept_rows_) return;
    std::memcpy(kept_.data() + static_cast<std::size_t>(next_row_) * row_floats_, rows.data(), rows.size_bytes());
    kept_rows_ = std::max(kept_rows_, next_row_ + static_cast<std::int64_t>(rows.size() / row_floats_));
  }

  // The strips of display rows [next_row_, next_row_ + count), each on some
  // thread through that thread's own handle (libtiff's are not thread-safe),
  // put in place there. A strip that runs past the band is kept for the
  // next one, so no strip is decoded twice in a pass.
  void decode_strips_in_parallel(std::span<float> rows, std::int64_t count) {
    const std::int64_t first = next_row_, end = next_row_ + count, strip_rows = layout_.rows_per_strip;
    const std::int64_t first_strip = first / strip_rows, strips = (end - 1) / strip_rows + 1 - first_strip;
    if (strip_bytes_.size() < static_cast<std::size_t>(strips)) strip_bytes_.resize(static_cast<std::size_t>(strips));
    if (strip_decoders_.size() < static_cast<std::size_t>(parallel::thread_count()))
      strip_decoders_.resize(static_cast<std::size_t>(parallel::thread_count()));
    const bool carried = carried_strip_ == first_strip;
    if (carried) strip_bytes_.front().swap(carried_bytes_);
    carried_strip_ = -1;
    std::atomic<std::int64_t> decoded{0};
    parallel::for_each_index(strips, [&](std::int64_t i, int thread) {
      const std::int64_t strip = first_strip + i;
      const std::int64_t r0 = strip * strip_rows, r1 = std::min(r0 + strip_rows, layout_.file_height);
      std::vector<unsigned char>& bytes = strip_bytes_[static_cast<std::size_t>(i)];
      if (i > 0 || !carried) {
        decode_strip(strip, r1 - r0, bytes, thread);
        decoded += r1 - r0;
      }
      for (std::int64_t row = std::max(r0, first); row < std::min(r1, end); ++row)
        scatter(bytes.data() + static_cast<std::size_t>(row - r0) * layout_.chunk_bytes, row, 0, layout_.file_width, 0,
                {rows.data(), info_.width, 0, first});
    });
    const std::int64_t last_strip = first_strip + strips - 1;
    if (std::min((last_strip + 1) * strip_rows, layout_.file_height) > end) {
      carried_strip_ = last_strip;
      carried_bytes_.swap(strip_bytes_[static_cast<std::size_t>(strips - 1)]);
    }
    decoded_scanlines_ += decoded;
    scanlines_decoded_in_parallel_ += decoded;
  }

  // Row by row, as the reader's own handle decodes: libtiff's whole-strip
  // read takes other code (libdeflate for Deflate, no byte-count check for
  // stored strips, PackBits runs across rows), which on a damaged strip can
  // succeed with other values or leave bytes unwritten.
  void decode_strip(std::int64_t strip, std::int64_t strip_rows, std::vector<unsigned char>& bytes, int thread) {
    std::unique_ptr<StripDecoder>& decoder = strip_decoders_[static_cast<std::size_t>(thread)];
    if (!decoder) decoder = std::make_unique<StripDecoder>(*input_, layout_.logluv_floats);
    Handle::Scope scope(decoder->handle);
    const std::size_t size = static_cast<std::size_t>(strip_rows) * layout_.chunk_bytes;
    if (bytes.size() < size) bytes.resize(size);
    const std::int64_t first_row = strip * layout_.rows_per_strip;
    for (std::int64_t r = 0; r < strip_rows; ++r) {
      decoder->handle.state().clear_error();
      if (TIFFReadScanline(decoder->handle.get(), bytes.data() + static_cast<std::size_t>(r) * layout_.chunk_bytes,
                           static_cast<std::uint32_t>(first_row + r), 0) < 0)
        decoder->handle.fail("cannot decode file row " + std::to_string(first_row + r + 1));
    }
  }

  // A thread's own reader of the file and libtiff handle over it.
  struct StripDecoder {
    StripDecoder(const InputFile& file, bool logluv_floats)
        : input(std::make_unique<InputFile>(file.duplicate())), handle(Handle::open_input(*input)) {
      Handle::Scope scope(handle);
      if (logluv_floats) ask_for_floats(handle);
    }
    std::unique_ptr<InputFile> input;  // before handle, which reads it until it closes
    Handle handle;
  };

  void fill_band(std::int64_t first_row) {
    const std::int64_t rows = std::min(band_.capacity(), info_.height - first_row);
    band_.fill(first_row, rows, [&](std::span<float> band) {
      decode_region(region_for(layout_, first_row, first_row + rows), {band.data(), info_.width, 0, first_row});
    });
  }

  // Transposed orientations: blocks of file rows are display columns
  // [x0, x0 + rows) across every display row; each block is decoded into
  // memory, then its rows' pieces go to the spool. Separate planes in
  // strips take one pass over the file each: libtiff decodes a strip
  // forward only, so going back to the first plane's strip for every block
  // would decode it again from its start (every block, when one strip holds
  // the plane). A later pass reads its block back to add its channel.
  void fill_spool() {
    const std::int64_t width = info_.width, height = info_.height;
    spool_ = formats::DisplayOrderSpool(input_->name(), width, height, 3 * sizeof(float), band_bytes_);
    // A block of file rows is display columns across every display row
    // (transposed orientations) or display rows across every column.
    const bool transposed = layout_.transposed();
    const std::size_t file_row_bytes = static_cast<std::size_t>(transposed ? height : width) * 3 * sizeof(float);
    std::int64_t block_rows = std::clamp<std::int64_t>(
        static_cast<std::int64_t>(std::min(band_bytes_, max_block_bytes) / file_row_bytes), 1, layout_.file_height);
    // Whole tiles (a tile across two blocks would be decoded twice).
    if (layout_.tiled) block_rows = std::max(block_rows - block_rows % layout_.tile_length, layout_.tile_length);
    std::vector<float> block(static_cast<std::size_t>(block_rows) * file_row_bytes / sizeof(float));
    const bool right = layout_.orientation == ORIENTATION_RIGHTTOP || layout_.orientation == ORIENTATION_RIGHTBOT;
    const bool bottom = layout_.orientation == ORIENTATION_BOTRIGHT || layout_.orientation == ORIENTATION_BOTLEFT;
    const bool plane_by_plane = layout_.separate && !layout_.tiled && layout_.planes_needed() > 1;
    const std::size_t passes = plane_by_plane ? layout_.planes_needed() : 1;
    for (std::size_t pass = 0; pass < passes; ++pass) {
      for (std::int64_t r0 = 0; r0 < layout_.file_height; r0 += block_rows) {
        const std::int64_t r1 = std::min(r0 + block_rows, layout_.file_height);
        const std::int64_t rows = r1 - r0;
        const Target target = transposed ? Target{block.data(), rows, right ? layout_.file_height - r1 : r0, 0}
                                         : Target{block.data(), width, 0, bottom ? layout_.file_height - r1 : r0};
        // The block's pieces, one a display row, and where they go.
        const std::int64_t pieces = transposed ? height : rows;
        const auto piece = [&](std::int64_t i) {
          return std::span(reinterpret_cast<unsigned char*>(block.data() + static_cast<std::size_t>(i * target.stride) * 3),
                           static_cast<std::size_t>(target.stride) * 3 * sizeof(float));
        };
        if (pass > 0)
          for (std::int64_t i = 0; i < pieces; ++i) spool_.get(target.x0, target.y0 + i, piece(i));
        decode_region({0, layout_.file_width, r0, r1}, target,
                      plane_by_plane ? Planes{pass, pass + 1} : Planes{0, layout_.planes_needed()});
        for (std::int64_t i = 0; i < pieces; ++i) spool_.put(target.x0, target.y0 + i, piece(i));
      }
    }
    spool_filled_ = true;
  }

  // Planes [first, last) of the file.
  struct Planes {
    std::size_t first = 0, last = 0;
  };

  void decode_region(const FileRegion& region, const Target& target) {
    decode_region(region, target, Planes{0, layout_.planes_needed()});
  }

  void decode_region(const FileRegion& region, const Target& target, Planes planes) {
      Handle::Scope scope(handle_);
      if (!layout_.tiled) {
        for (std::size_t plane = planes.first; plane < planes.last; ++plane) {
          for (std::int64_t row = region.r0; row < region.r1; ++row) {
            read_scanline(row, plane);
            scatter(chunk_.data() + static_cast<std::size_t>(region.c0) * layout_.step_bytes(), row, region.c0,
                    region.c1, plane, target);
          }
        }
      } else {
        const std::int64_t tile_width = layout_.tile_width, tile_length = layout_.tile_length;
        for (std::int64_t top = region.r0 - region.r0 % tile_length; top < region.r1; top += tile_length) {
          for (std::int64_t left = region.c0 - region.c0 % tile_width; left < region.c1; left += tile_width) {
            const std::int64_t c0 = std::max(left, region.c0), c1 = std::min(left + tile_width, region.c1);
            const std::int64_t r0 = std::max(top, region.r0), r1 = std::min(top + tile_length, region.r1);
            for (std::size_t plane = planes.first; plane < planes.last; ++plane) {
              read_tile(left, top, plane);
              for (std::int64_t row = r0; row < r1; ++row) {
                const unsigned char* source = chunk_.data() +
                                              static_cast<std::size_t>(row - top) * layout_.tile_row_bytes +
                                              static_cast<std::size_t>(c0 - left) * layout_.step_bytes();
                scatter(source, row, c0, c1, plane, target);
              }
            }
          }
        }
      }
  }

  // Blocks of file rows decoded at a time for the spool.
  static constexpr std::size_t max_block_bytes = std::size_t{16} << 20;

  std::unique_ptr<InputFile> input_;  // before handle_: libtiff's callbacks use it until the handle closes
  Handle handle_;
  Layout layout_;
  ImageInfo info_;
  std::size_t row_floats_ = 0;
  std::vector<unsigned char> chunk_;  // one decoded scanline or tile
  std::size_t next_plane_ = 0;        // where libtiff's strip decoder stands
  std::int64_t next_scanline_ = 0;
  std::int64_t decoded_scanlines_ = 0;  // every plane's, for decoded_scanlines()
  std::int64_t scanlines_decoded_in_parallel_ = 0;
  bool strips_in_parallel_ = false;  // the layout allows it, and it has not failed
  memory::PageBuffer<float> kept_;    // the decoded picture within --memory-budget, else empty
  std::int64_t kept_rows_ = 0;        // rows of kept_ filled, from the top
  std::vector<std::unique_ptr<StripDecoder>> strip_decoders_;  // by thread number, opened on first use
  std::vector<std::vector<unsigned char>> strip_bytes_;         // a band's decoded strips
  std::int64_t carried_strip_ = -1;                             // decoded, past the last band's end
  std::vector<unsigned char> carried_bytes_;
  bool banded_ = false;
  using Band = formats::RowBand<std::vector<float>>;
  Band band_;
  std::size_t band_bytes_;
  bool spooled_ = false;
  bool spool_filled_ = false;
  formats::DisplayOrderSpool spool_;
  std::int64_t next_row_ = 0;
};

}  // namespace

namespace {

// The reader behind `reader`, for the tests' counts.
const TiffReader& tiff_reader(const ImageReader& reader, const char* asked) {
  const auto* tiff = dynamic_cast<const TiffReader*>(&reader);
  if (!tiff) throw std::invalid_argument(std::string(asked) + ": not a TIFF reader");
  return *tiff;
}

std::unique_ptr<ImageReader> open_tiff_reader(InputFile input, std::size_t band_bytes, std::size_t memory_budget) {
  auto file = std::make_unique<InputFile>(std::move(input));
  Handle handle = Handle::open_input(*file);
  Opened opened = HeaderReader(handle, *file).read();
  return std::make_unique<TiffReader>(std::move(file), std::move(handle), std::move(opened), band_bytes, memory_budget);
}

}  // namespace

#if WARDTONE_IN_MODULE
// The module's entries (tiff_loader.cpp finds them with dlsym): C names,
// and none of the library's own, which the loader defines.
extern "C" ImageReader* wardtone_tiff_open_reader(InputFile& input, std::size_t band_bytes,
                                                  std::size_t memory_budget) {
  return open_tiff_reader(std::move(input), band_bytes, memory_budget).release();
}
extern "C" std::int64_t wardtone_tiff_decoded_scanlines(const ImageReader& reader) {
  return tiff_reader(reader, "decoded_scanlines").decoded_scanlines();
}
extern "C" std::int64_t wardtone_tiff_scanlines_decoded_in_parallel(const ImageReader& reader) {
  return tiff_reader(reader, "scanlines_decoded_in_parallel").scanlines_decoded_in_parallel();
}
extern "C" bool wardtone_tiff_keeps_decoded_rows(const ImageReader& reader) {
  return tiff_reader(reader, "keeps_decoded_rows").keeps_decoded_rows();
}
#else
std::unique_ptr<ImageReader> open_reader(InputFile input, std::size_t memory_budget) {
  return open_tiff_reader(std::move(input), detail::default_band_bytes, memory_budget);
}

std::int64_t detail::decoded_scanlines(const ImageReader& reader) {
  return tiff_reader(reader, "decoded_scanlines").decoded_scanlines();
}

std::int64_t detail::scanlines_decoded_in_parallel(const ImageReader& reader) {
  return tiff_reader(reader, "scanlines_decoded_in_parallel").scanlines_decoded_in_parallel();
}

bool detail::keeps_decoded_rows(const ImageReader& reader) {
  return tiff_reader(reader, "keeps_decoded_rows").keeps_decoded_rows();
}

std::unique_ptr<ImageReader> detail::open_reader(InputFile input, std::size_t band_bytes, std::size_t memory_budget) {
  return open_tiff_reader(std::move(input), band_bytes, memory_budget);
}
#endif

}  // namespace wardtone::tiff
