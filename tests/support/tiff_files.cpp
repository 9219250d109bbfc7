// SPDX-License-Identifier: MIT
#include "support/tiff_files.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <utility>

namespace wardtone::testing {
namespace {

using Buffer = MemoryTiff::Buffer;

Buffer& buffer_of(thandle_t handle) { return *static_cast<Buffer*>(handle); }

tmsize_t memory_read(thandle_t handle, void* data, tmsize_t size) {
  Buffer& buffer = buffer_of(handle);
  if (buffer.position >= buffer.bytes.size()) return 0;
  const auto count = std::min<std::uint64_t>(static_cast<std::uint64_t>(size), buffer.bytes.size() - buffer.position);
  std::memcpy(data, buffer.bytes.data() + buffer.position, count);
  buffer.position += count;
  return static_cast<tmsize_t>(count);
}

tmsize_t memory_write(thandle_t handle, void* data, tmsize_t size) {
  Buffer& buffer = buffer_of(handle);
  const auto count = static_cast<std::uint64_t>(size);
  if (buffer.position + count > buffer.bytes.size()) buffer.bytes.resize(buffer.position + count);
  std::memcpy(buffer.bytes.data() + buffer.position, data, count);
  buffer.position += count;
  return size;
}

toff_t memory_seek(thandle_t handle, toff_t offset, int whence) {
  Buffer& buffer = buffer_of(handle);
  const auto delta = static_cast<std::int64_t>(offset);
  std::int64_t target = whence == SEEK_SET   ? delta
                        : whence == SEEK_CUR ? static_cast<std::int64_t>(buffer.position) + delta
                                             : static_cast<std::int64_t>(buffer.bytes.size()) + delta;
  if (target < 0) return static_cast<toff_t>(-1);
  buffer.position = static_cast<std::uint64_t>(target);
  return buffer.position;
}

int memory_close(thandle_t) { return 0; }
toff_t memory_size(thandle_t handle) { return buffer_of(handle).bytes.size(); }
int memory_map(thandle_t, void**, toff_t*) { return 0; }
void memory_unmap(thandle_t, void*, toff_t) {}

void put_half_or_float(std::vector<std::uint8_t>& chunk, std::size_t index, int bits, float value) {
  if (bits == 32) {
    std::memcpy(chunk.data() + index * 4, &value, 4);
  } else {
    const std::uint16_t half = half_bits(static_cast<int>(value));
    std::memcpy(chunk.data() + index * 2, &half, 2);
  }
}

void append16(std::vector<std::uint8_t>& out, std::uint32_t value) {
  out.push_back(static_cast<std::uint8_t>(value & 0xff));
  out.push_back(static_cast<std::uint8_t>((value >> 8) & 0xff));
}

void append32(std::vector<std::uint8_t>& out, std::uint32_t value) {
  append16(out, value & 0xffff);
  append16(out, value >> 16);
}

std::vector<std::uint8_t> read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open " + path.string());
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// SGILOG's run-length scheme, per row and byte plane, most significant
// plane first: a byte >= 128 starts a run of (byte - 126) copies of the next
// byte; a byte below 128 is a count of literal bytes that follow.
void decode_planes(const std::uint8_t*& at, const std::uint8_t* end, std::vector<std::uint32_t>& codes, int planes) {
  std::fill(codes.begin(), codes.end(), 0u);
  for (int plane = planes - 1; plane >= 0; --plane) {
    const int shift = 8 * plane;
    std::size_t i = 0;
    while (i < codes.size()) {
      if (at >= end) throw std::runtime_error("SGILOG data ends inside a row");
      const std::uint8_t control = *at++;
      if (control >= 128) {
        if (at >= end) throw std::runtime_error("SGILOG run without its byte");
        const std::uint32_t byte = *at++;
        for (int n = control - 126; n > 0 && i < codes.size(); --n) codes[i++] |= byte << shift;
      } else {
        for (int n = control; n > 0 && i < codes.size(); --n) {
          if (at >= end) throw std::runtime_error("SGILOG literal past the end");
          codes[i++] |= static_cast<std::uint32_t>(*at++) << shift;
        }
      }
    }
  }
}

}  // namespace

void check_tiff(long long result, const char* what) {
  if (result <= 0) throw std::runtime_error(std::string("libtiff failed: ") + what);
}

MemoryTiff MemoryTiff::create(const char* mode) {
  auto buffer = std::make_unique<Buffer>();
  TIFF* tiff = TIFFClientOpen("memory", mode, buffer.get(), memory_read, memory_write, memory_seek, memory_close,
                              memory_size, memory_map, memory_unmap);
  if (tiff == nullptr) throw std::runtime_error(std::string("TIFFClientOpen failed, mode ") + mode);
  return MemoryTiff(std::move(buffer), tiff);
}

MemoryTiff MemoryTiff::open(std::vector<std::uint8_t> bytes) {
  auto buffer = std::make_unique<Buffer>();
  buffer->bytes = std::move(bytes);
  TIFF* tiff = TIFFClientOpen("memory", "rm", buffer.get(), memory_read, memory_write, memory_seek, memory_close,
                              memory_size, memory_map, memory_unmap);
  if (tiff == nullptr) throw std::runtime_error("TIFFClientOpen could not read the file");
  return MemoryTiff(std::move(buffer), tiff);
}

MemoryTiff MemoryTiff::open(const std::filesystem::path& path) { return open(read_file(path)); }

MemoryTiff::MemoryTiff(MemoryTiff&& other) noexcept
    : buffer_(std::move(other.buffer_)), tiff_(std::exchange(other.tiff_, nullptr)) {}

MemoryTiff::~MemoryTiff() {
  if (tiff_ != nullptr) TIFFClose(tiff_);
}

std::vector<std::uint8_t> MemoryTiff::finish() {
  if (tiff_ != nullptr) TIFFClose(std::exchange(tiff_, nullptr));
  return std::move(buffer_->bytes);
}

std::uint16_t half_bits(int value) {
  if (value < 0 || value > 2048) throw std::invalid_argument("half_bits: 0..2048 only");
  if (value == 0) return 0;
  int exponent = 0;
  while ((value >> (exponent + 1)) != 0) ++exponent;
  const int mantissa = (value << (10 - exponent)) - 1024;
  return static_cast<std::uint16_t>(((exponent + 15) << 10) | mantissa);
}

std::vector<std::uint8_t> make_tiff(const StoredTiff& spec,
                                    const std::function<float(std::uint32_t, std::uint32_t, int)>& value) {
  MemoryTiff file = MemoryTiff::create(spec.mode);
  TIFF* tiff = file.get();
  const bool logluv = spec.photometric == PHOTOMETRIC_LOGLUV || spec.photometric == PHOTOMETRIC_LOGL;
  check_tiff(TIFFSetField(tiff, TIFFTAG_IMAGEWIDTH, spec.width), "width");
  check_tiff(TIFFSetField(tiff, TIFFTAG_IMAGELENGTH, spec.height), "height");
  check_tiff(TIFFSetField(tiff, TIFFTAG_SAMPLESPERPIXEL, static_cast<std::uint16_t>(spec.samples)), "samples");
  check_tiff(TIFFSetField(tiff, TIFFTAG_PHOTOMETRIC, spec.photometric), "photometric");
  check_tiff(TIFFSetField(tiff, TIFFTAG_COMPRESSION, spec.compression), "compression");
  check_tiff(TIFFSetField(tiff, TIFFTAG_PLANARCONFIG,
                          static_cast<std::uint16_t>(spec.separate ? PLANARCONFIG_SEPARATE : PLANARCONFIG_CONTIG)),
             "planar");
  check_tiff(TIFFSetField(tiff, TIFFTAG_ORIENTATION, spec.orientation), "orientation");
  int bits = spec.bits;
  if (logluv) {
    check_tiff(TIFFSetField(tiff, TIFFTAG_SGILOGDATAFMT, SGILOGDATAFMT_FLOAT), "sgilog data format");
    bits = 32;
  } else {
    check_tiff(TIFFSetField(tiff, TIFFTAG_BITSPERSAMPLE, static_cast<std::uint16_t>(spec.bits)), "bits");
    check_tiff(TIFFSetField(tiff, TIFFTAG_SAMPLEFORMAT, static_cast<std::uint16_t>(SAMPLEFORMAT_IEEEFP)), "format");
  }
  if (spec.samples == 2 || spec.samples == 4) {
    const std::uint16_t extra[] = {EXTRASAMPLE_UNASSALPHA};
    check_tiff(TIFFSetField(tiff, TIFFTAG_EXTRASAMPLES, 1, extra), "extra samples");
  }
  if (spec.predictor != PREDICTOR_NONE) check_tiff(TIFFSetField(tiff, TIFFTAG_PREDICTOR, spec.predictor), "predictor");
  if (spec.stonits) check_tiff(TIFFSetField(tiff, TIFFTAG_STONITS, *spec.stonits), "stonits");
  if (!spec.software.empty()) check_tiff(TIFFSetField(tiff, TIFFTAG_SOFTWARE, spec.software.c_str()), "software");

  const int planes = spec.separate ? spec.samples : 1;
  const int per_pixel = spec.separate ? 1 : spec.samples;
  if (!spec.tiled) {
    check_tiff(TIFFSetField(tiff, TIFFTAG_ROWSPERSTRIP, spec.rows_per_strip), "rows per strip");
    const std::uint32_t strips_per_plane = (spec.height + spec.rows_per_strip - 1) / spec.rows_per_strip;
    for (int plane = 0; plane < planes; ++plane) {
      for (std::uint32_t strip = 0; strip < strips_per_plane; ++strip) {
        const std::uint32_t top = strip * spec.rows_per_strip;
        const std::uint32_t rows = std::min(spec.rows_per_strip, spec.height - top);
        std::vector<std::uint8_t> chunk(static_cast<std::size_t>(rows) * spec.width * per_pixel * bits / 8);
        std::size_t index = 0;
        for (std::uint32_t r = top; r < top + rows; ++r)
          for (std::uint32_t c = 0; c < spec.width; ++c)
            for (int s = 0; s < per_pixel; ++s)
              put_half_or_float(chunk, index++, bits, value(c, r, spec.separate ? plane : s));
        check_tiff(TIFFWriteEncodedStrip(tiff, static_cast<std::uint32_t>(plane) * strips_per_plane + strip,
                                         chunk.data(), static_cast<tmsize_t>(chunk.size())),
                   "write strip");
      }
    }
  } else {
    check_tiff(TIFFSetField(tiff, TIFFTAG_TILEWIDTH, spec.tile_width), "tile width");
    check_tiff(TIFFSetField(tiff, TIFFTAG_TILELENGTH, spec.tile_length), "tile length");
    for (int plane = 0; plane < planes; ++plane) {
      for (std::uint32_t top = 0; top < spec.height; top += spec.tile_length) {
        for (std::uint32_t left = 0; left < spec.width; left += spec.tile_width) {
          // Whole tiles; the parts past the picture's edge hold junk that must not show.
          std::vector<std::uint8_t> chunk(static_cast<std::size_t>(spec.tile_width) * spec.tile_length * per_pixel *
                                          bits / 8);
          std::size_t index = 0;
          for (std::uint32_t r = top; r < top + spec.tile_length; ++r)
            for (std::uint32_t c = left; c < left + spec.tile_width; ++c)
              for (int s = 0; s < per_pixel; ++s) {
                const bool inside = r < spec.height && c < spec.width;
                put_half_or_float(chunk, index++, bits, inside ? value(c, r, spec.separate ? plane : s) : 2000.0f);
              }
          const std::uint32_t tile = TIFFComputeTile(tiff, left, top, 0, static_cast<std::uint16_t>(plane));
          check_tiff(TIFFWriteEncodedTile(tiff, tile, chunk.data(), static_cast<tmsize_t>(chunk.size())), "tile");
        }
      }
    }
  }
  return file.finish();
}

std::vector<std::uint8_t> raw_tiff(std::vector<RawEntry> entries, const std::vector<std::uint8_t>& data) {
  std::sort(entries.begin(), entries.end(), [](const RawEntry& a, const RawEntry& b) { return a.tag < b.tag; });
  // Header, IFD (count, 12-byte entries, next offset), out-of-line values, data.
  const std::uint32_t ifd_bytes = 2 + 12 * static_cast<std::uint32_t>(entries.size()) + 4;
  std::vector<std::uint8_t> extra;
  const std::uint32_t extra_start = 8 + ifd_bytes;
  std::uint32_t extra_bytes = 0;
  for (const RawEntry& entry : entries) {
    const std::uint32_t size = (entry.type == 3 ? 2u : 4u) * static_cast<std::uint32_t>(entry.values.size());
    if (size > 4) extra_bytes += size;
  }
  const std::uint32_t data_start = extra_start + extra_bytes;

  std::vector<std::uint8_t> out = {'I', 'I', 42, 0};
  append32(out, 8);
  append16(out, static_cast<std::uint32_t>(entries.size()));
  for (const RawEntry& entry : entries) {
    append16(out, entry.tag);
    append16(out, entry.type);
    append32(out, static_cast<std::uint32_t>(entry.values.size()));
    std::vector<std::uint8_t> value;
    for (std::uint32_t v : entry.values) {
      const std::uint32_t stored = entry.offset_into_data ? v + data_start : v;
      if (entry.type == 3) {
        append16(value, stored);
      } else {
        append32(value, stored);
      }
    }
    if (value.size() <= 4) {
      value.resize(4, 0);
      out.insert(out.end(), value.begin(), value.end());
    } else {
      append32(out, extra_start + static_cast<std::uint32_t>(extra.size()));
      extra.insert(extra.end(), value.begin(), value.end());
    }
  }
  append32(out, 0);
  out.insert(out.end(), extra.begin(), extra.end());
  out.insert(out.end(), data.begin(), data.end());
  return out;
}

IntegerTiff read_integer_tiff(const std::filesystem::path& path) {
  MemoryTiff file = MemoryTiff::open(path);
  TIFF* tiff = file.get();
  IntegerTiff out;
  check_tiff(TIFFGetField(tiff, TIFFTAG_IMAGEWIDTH, &out.width), "width");
  check_tiff(TIFFGetField(tiff, TIFFTAG_IMAGELENGTH, &out.height), "height");
  check_tiff(TIFFGetFieldDefaulted(tiff, TIFFTAG_BITSPERSAMPLE, &out.bits), "bits");
  check_tiff(TIFFGetFieldDefaulted(tiff, TIFFTAG_SAMPLESPERPIXEL, &out.samples), "samples");
  check_tiff(TIFFGetField(tiff, TIFFTAG_PHOTOMETRIC, &out.photometric), "photometric");
  check_tiff(TIFFGetFieldDefaulted(tiff, TIFFTAG_COMPRESSION, &out.compression), "compression");
  check_tiff(TIFFGetFieldDefaulted(tiff, TIFFTAG_PREDICTOR, &out.predictor), "predictor");
  check_tiff(TIFFGetFieldDefaulted(tiff, TIFFTAG_PLANARCONFIG, &out.planar), "planar");
  check_tiff(TIFFGetFieldDefaulted(tiff, TIFFTAG_ROWSPERSTRIP, &out.rows_per_strip), "rows per strip");
  out.strips = TIFFNumberOfStrips(tiff);
  out.big_tiff = TIFFIsBigTIFF(tiff) != 0;
  char* text = nullptr;
  if (TIFFGetField(tiff, TIFFTAG_IMAGEDESCRIPTION, &text) == 1) out.description = text;
  if (TIFFGetField(tiff, TIFFTAG_SOFTWARE, &text) == 1) out.software = text;
  std::uint16_t* red = nullptr;
  std::uint16_t* green = nullptr;
  std::uint16_t* blue = nullptr;
  if (TIFFGetField(tiff, TIFFTAG_TRANSFERFUNCTION, &red, &green, &blue) == 1 && red != nullptr)
    out.transfer.assign(red, red + (std::size_t{1} << out.bits));
  float* floats = nullptr;
  if (TIFFGetField(tiff, TIFFTAG_WHITEPOINT, &floats) == 1) out.white_point.assign(floats, floats + 2);
  if (TIFFGetField(tiff, TIFFTAG_PRIMARYCHROMATICITIES, &floats) == 1) out.primaries.assign(floats, floats + 6);

  const std::size_t row_samples = static_cast<std::size_t>(out.width) * out.samples;
  std::vector<std::uint8_t> row(static_cast<std::size_t>(TIFFScanlineSize64(tiff)));
  out.samples_data.reserve(row_samples * out.height);
  for (std::uint32_t r = 0; r < out.height; ++r) {
    check_tiff(TIFFReadScanline(tiff, row.data(), r, 0) + 1, "read scanline");
    for (std::size_t i = 0; i < row_samples; ++i) {
      if (out.bits == 16) {
        std::uint16_t v;
        std::memcpy(&v, row.data() + 2 * i, 2);
        out.samples_data.push_back(v);
      } else {
        out.samples_data.push_back(row[i]);
      }
    }
  }
  return out;
}

HandDecodedLogLuv decode_logluv_by_hand(const std::filesystem::path& path) {
  MemoryTiff file = MemoryTiff::open(path);
  TIFF* tiff = file.get();
  HandDecodedLogLuv out;
  std::uint16_t photometric = 0, compression = 0, orientation = 1;
  std::uint32_t rows_per_strip = 0;
  check_tiff(TIFFGetField(tiff, TIFFTAG_IMAGEWIDTH, &out.width), "width");
  check_tiff(TIFFGetField(tiff, TIFFTAG_IMAGELENGTH, &out.height), "height");
  check_tiff(TIFFGetField(tiff, TIFFTAG_PHOTOMETRIC, &photometric), "photometric");
  check_tiff(TIFFGetField(tiff, TIFFTAG_COMPRESSION, &compression), "compression");
  check_tiff(TIFFGetFieldDefaulted(tiff, TIFFTAG_ROWSPERSTRIP, &rows_per_strip), "rows per strip");
  TIFFGetFieldDefaulted(tiff, TIFFTAG_ORIENTATION, &orientation);
  if (orientation != ORIENTATION_TOPLEFT || TIFFIsTiled(tiff))
    throw std::runtime_error("hand decoder: strips, orientation 1 only");
  double stonits = 0.0;
  if (TIFFGetField(tiff, TIFFTAG_STONITS, &stonits) == 1) out.stonits = stonits;
  out.luv = photometric == PHOTOMETRIC_LOGLUV;
  rows_per_strip = std::min(rows_per_strip, out.height);

  out.xyz.reserve(static_cast<std::size_t>(out.width) * out.height * 3);
  std::vector<std::uint32_t> codes(out.width);
  const std::uint32_t strips = TIFFNumberOfStrips(tiff);
  for (std::uint32_t strip = 0; strip < strips; ++strip) {
    const auto size = static_cast<std::size_t>(TIFFGetStrileByteCount(tiff, strip));
    std::vector<std::uint8_t> raw(size);
    check_tiff(TIFFReadRawStrip(tiff, strip, raw.data(), static_cast<tmsize_t>(size)) + 1, "raw strip");
    const std::uint8_t* at = raw.data();
    const std::uint8_t* end = raw.data() + raw.size();
    const std::uint32_t rows = std::min(rows_per_strip, out.height - strip * rows_per_strip);
    for (std::uint32_t r = 0; r < rows; ++r) {
      if (compression == COMPRESSION_SGILOG24) {
        // Three bytes per pixel, most significant first, no run-length coding.
        for (auto& code : codes) {
          if (end - at < 3) throw std::runtime_error("LogLuv24 strip too short");
          code = static_cast<std::uint32_t>(at[0]) << 16 | static_cast<std::uint32_t>(at[1]) << 8 | at[2];
          at += 3;
        }
      } else {
        decode_planes(at, end, codes, out.luv ? 4 : 2);
      }
      for (std::uint32_t code : codes) {
        double big_x = 0.0, big_y = 0.0, big_z = 0.0;
        if (!out.luv) {
          const std::uint32_t le = code & 0x7fff;
          big_y = le == 0 ? 0.0 : std::exp2((le + 0.5) / 256.0 - 64.0);
          if (code & 0x8000) big_y = -big_y;
        } else if (compression == COMPRESSION_SGILOG24) {
          const std::uint32_t le = (code >> 14) & 0x3ff;
          big_y = le == 0 ? 0.0 : std::exp2((le + 0.5) / 64.0 - 12.0);
          // The 14-bit chroma index needs LogLuv's u'v' table, which libtiff
          // does not export: X and Z stay unknown.
          big_x = big_z = std::nan("");
        } else {
          const std::uint32_t le = (code >> 16) & 0x7fff;
          big_y = le == 0 ? 0.0 : std::exp2((le + 0.5) / 256.0 - 64.0);
          if (code & 0x80000000u) big_y = -big_y;
          if (big_y != 0.0) {
            // CIE 1976 u'v' to xy, then X = x/y Y, Z = (1 - x - y)/y Y.
            const double u = (((code >> 8) & 0xff) + 0.5) / 410.0;
            const double v = ((code & 0xff) + 0.5) / 410.0;
            const double s = 1.0 / (6.0 * u - 16.0 * v + 12.0);
            const double x = 9.0 * u * s, y = 4.0 * v * s;
            big_x = x / y * big_y;
            big_z = (1.0 - x - y) / y * big_y;
          }
        }
        out.xyz.push_back(big_x);
        out.xyz.push_back(big_y);
        out.xyz.push_back(big_z);
      }
    }
  }
  return out;
}

}  // namespace wardtone::testing
