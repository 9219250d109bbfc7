// SPDX-License-Identifier: MIT
#include "decoder_inputs.hpp"

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfCompression.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfStandardAttributes.h>
#include <Imath/half.h>
#include <tiffio.h>

#include <algorithm>
#include <bit>
#include <span>
#include <cstdint>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "wardtone/core/color.hpp"
#include "wardtone/formats/radiance.hpp"
#include "wardtone/io/output_file.hpp"
#include "workload.hpp"

namespace wardtone::bench {

namespace {

constexpr double radiance_efficacy = 179.0;  // lm/W: stored RGBE to cd/m²

void write_radiance(const std::filesystem::path& path, radiance::ScanlineEncoding encoding) {
  const Workload& workload = Workload::get();
  const auto [width, height] = workload.size;
  OutputFile output(path.string());
  const std::string header = fmt::format(
      "#?RADIANCE\nSOFTWARE=wardtone_bench\nFORMAT=32-bit_rle_rgbe\n\n-Y {} +X {}\n", height, width);
  output.write(header.data(), header.size());
  std::vector<radiance::Rgbe> pixels(static_cast<std::size_t>(width));
  std::vector<std::uint8_t> bytes;
  for (std::int64_t y = 0; y < height; ++y) {
    const auto row = workload.stored_row(y);
    for (std::size_t x = 0; x < pixels.size(); ++x)
      pixels[x] = radiance::encode_rgbe(row[3 * x], row[3 * x + 1], row[3 * x + 2]);
    bytes.clear();
    radiance::encode_scanline(pixels, encoding, bytes);
    output.write(bytes.data(), bytes.size());
  }
  output.commit();
}

// "+X W -Y H": file scanline s is display column s, top to bottom.
void write_radiance_x_major(const std::filesystem::path& path) {
  const Workload& workload = Workload::get();
  const auto [width, height] = workload.size;
  OutputFile output(path.string());
  const std::string header = fmt::format(
      "#?RADIANCE\nSOFTWARE=wardtone_bench\nFORMAT=32-bit_rle_rgbe\n\n+X {} -Y {}\n", width, height);
  output.write(header.data(), header.size());
  std::vector<radiance::Rgbe> pixels(static_cast<std::size_t>(height));
  std::vector<std::uint8_t> bytes;
  for (std::int64_t x = 0; x < width; ++x) {
    for (std::int64_t y = 0; y < height; ++y) {
      const float* rgb = workload.stored_row(y).data() + 3 * x;
      pixels[static_cast<std::size_t>(y)] = radiance::encode_rgbe(rgb[0], rgb[1], rgb[2]);
    }
    bytes.clear();
    radiance::encode_scanline(pixels, radiance::ScanlineEncoding::new_rle, bytes);
    output.write(bytes.data(), bytes.size());
  }
  output.commit();
}

void write_openexr(const std::filesystem::path& path, Imf::Compression compression) {
  const Workload& workload = Workload::get();
  const auto [width, height] = workload.size;
  Imf::Header header(static_cast<int>(width), static_cast<int>(height));
  header.compression() = compression;
  Imf::addWhiteLuminance(header, static_cast<float>(radiance_efficacy));
  for (const char* name : {"R", "G", "B"}) header.channels().insert(name, Imf::Channel(Imf::HALF));
  Imf::OutputFile file(path.c_str(), header);
  // OpenEXR converts pixel types when reading only, so the row is made HALF here.
  std::vector<half> row(static_cast<std::size_t>(width) * 3);
  // A y stride of 0 makes every scanline come from the one row buffer.
  char* base = reinterpret_cast<char*>(row.data());
  Imf::FrameBuffer frame;
  for (int c = 0; c < 3; ++c)
    frame.insert(std::string(1, "RGB"[c]), Imf::Slice(Imf::HALF, base + c * sizeof(half), 3 * sizeof(half), 0));
  file.setFrameBuffer(frame);
  for (std::int64_t y = 0; y < height; ++y) {
    const auto source = workload.stored_row(y);
    std::copy(source.begin(), source.end(), row.begin());
    file.writePixels(1);
  }
}

void check(long long result, const std::filesystem::path& path, const char* what) {
  if (result <= 0) throw std::runtime_error(fmt::format("{}: libtiff failed to {}", path.string(), what));
}

// Orientation 6 (transposed): file row r is display column width - 1 - r,
// file column c display row c. Separate planes: one Deflate strip per
// plane, the layout that a reader putting blocks of rows in display order
// must not decode again for each plane of each block (uncompressed strips
// would hide that: libtiff seeks in them).
void write_tiff(const std::filesystem::path& path, bool logluv, bool transposed = false, bool separate = false) {
  const Workload& workload = Workload::get();
  const auto [display_width, display_height] = workload.size;
  const std::int64_t width = transposed ? display_height : display_width;
  const std::int64_t height = transposed ? display_width : display_height;
  const std::unique_ptr<TIFF, void (*)(TIFF*)> tiff(TIFFOpen(path.c_str(), "w"), TIFFClose);
  if (!tiff) throw std::runtime_error(fmt::format("{}: libtiff cannot create it", path.string()));
  TIFF* t = tiff.get();
  check(TIFFSetField(t, TIFFTAG_IMAGEWIDTH, static_cast<std::uint32_t>(width)), path, "set the width");
  check(TIFFSetField(t, TIFFTAG_IMAGELENGTH, static_cast<std::uint32_t>(height)), path, "set the height");
  check(TIFFSetField(t, TIFFTAG_SAMPLESPERPIXEL, std::uint16_t{3}), path, "set the samples");
  check(TIFFSetField(t, TIFFTAG_PLANARCONFIG,
                     static_cast<std::uint16_t>(separate ? PLANARCONFIG_SEPARATE : PLANARCONFIG_CONTIG)), path,
        "set the layout");
  Mat3 to_xyz{};
  if (logluv) {
    check(TIFFSetField(t, TIFFTAG_PHOTOMETRIC, std::uint16_t{PHOTOMETRIC_LOGLUV}), path, "set LogLuv");
    check(TIFFSetField(t, TIFFTAG_COMPRESSION, std::uint16_t{COMPRESSION_SGILOG}), path, "set SGILOG");
    check(TIFFSetField(t, TIFFTAG_SGILOGDATAFMT, SGILOGDATAFMT_FLOAT), path, "set float data");
    check(TIFFSetField(t, TIFFTAG_STONITS, radiance_efficacy), path, "set STONITS");
    to_xyz = *rgb_to_xyz(workload.info.primaries);
  } else {
    check(TIFFSetField(t, TIFFTAG_PHOTOMETRIC, std::uint16_t{PHOTOMETRIC_RGB}), path, "set RGB");
    check(TIFFSetField(t, TIFFTAG_COMPRESSION,
                       static_cast<std::uint16_t>(separate ? COMPRESSION_ADOBE_DEFLATE : COMPRESSION_NONE)),
          path, "set the compression");
    check(TIFFSetField(t, TIFFTAG_BITSPERSAMPLE, std::uint16_t{32}), path, "set 32 bits");
    check(TIFFSetField(t, TIFFTAG_SAMPLEFORMAT, std::uint16_t{SAMPLEFORMAT_IEEEFP}), path, "set float samples");
  }
  check(TIFFSetField(t, TIFFTAG_ROWSPERSTRIP,
                     separate ? static_cast<std::uint32_t>(height) : TIFFDefaultStripSize(t, 0)), path,
        "set the strip size");
  if (transposed) check(TIFFSetField(t, TIFFTAG_ORIENTATION, std::uint16_t{ORIENTATION_RIGHTTOP}), path, "orient");
  std::vector<float> row(static_cast<std::size_t>(width) * 3);
  std::vector<float> column(transposed ? row.size() : 0);
  // A copy: Clang 14 cannot capture a structured binding.
  const std::int64_t last_display_column = display_width - 1;
  // File row y into `row`, interleaved.
  auto make_row = [&](std::int64_t y) {
    std::span<const float> source;
    if (transposed) {
      for (std::int64_t c = 0; c < width; ++c)
        std::copy_n(workload.stored_row(c).data() + 3 * (last_display_column - y), 3, column.begin() + 3 * c);
      source = column;
    } else {
      source = workload.stored_row(y);
    }
    for (std::size_t x = 0; x < row.size(); x += 3) {
      if (logluv) {
        const Vec3 xyz = multiply(to_xyz, Vec3{source[x], source[x + 1], source[x + 2]});
        for (std::size_t c = 0; c < 3; ++c) row[x + c] = static_cast<float>(xyz[c]);
      } else {
        for (std::size_t c = 0; c < 3; ++c) row[x + c] = source[x + c];
      }
    }
  };
  if (!separate) {
    for (std::int64_t y = 0; y < height; ++y) {
      make_row(y);
      check(TIFFWriteScanline(t, row.data(), static_cast<std::uint32_t>(y), 0), path, "write a scanline");
    }
    return;
  }
  // A plane's strip is written whole before the next plane's.
  std::vector<float> plane_row(static_cast<std::size_t>(width));
  for (std::uint16_t plane = 0; plane < 3; ++plane) {
    for (std::int64_t y = 0; y < height; ++y) {
      make_row(y);
      for (std::size_t x = 0; x < plane_row.size(); ++x) plane_row[x] = row[3 * x + plane];
      check(TIFFWriteScanline(t, plane_row.data(), static_cast<std::uint32_t>(y), plane), path, "write a scanline");
    }
  }
}

void write_pfm(const std::filesystem::path& path) {
  const Workload& workload = Workload::get();
  const auto [width, height] = workload.size;
  OutputFile output(path.string());
  // The scale's sign gives the byte order; the samples go out as the host has them.
  const char* scale = std::endian::native == std::endian::little ? "-1.0" : "1.0";
  const std::string header = fmt::format("PF\n{} {}\n{}\n", width, height, scale);
  output.write(header.data(), header.size());
  for (std::int64_t y = height - 1; y >= 0; --y) {
    const auto row = workload.stored_row(y);
    output.write(row.data(), row.size_bytes());
  }
  output.commit();
}

void write_input(DecoderInput input, const std::filesystem::path& path) {
  switch (input) {
    case DecoderInput::radiance_new_rle: return write_radiance(path, radiance::ScanlineEncoding::new_rle);
    case DecoderInput::radiance_old_rle: return write_radiance(path, radiance::ScanlineEncoding::old_rle);
    case DecoderInput::radiance_flat: return write_radiance(path, radiance::ScanlineEncoding::flat);
    case DecoderInput::openexr_zip: return write_openexr(path, Imf::ZIP_COMPRESSION);
    case DecoderInput::openexr_piz: return write_openexr(path, Imf::PIZ_COMPRESSION);
    case DecoderInput::openexr_none: return write_openexr(path, Imf::NO_COMPRESSION);
    case DecoderInput::tiff_float: return write_tiff(path, false);
    case DecoderInput::tiff_logluv: return write_tiff(path, true);
    case DecoderInput::pfm: return write_pfm(path);
    case DecoderInput::radiance_x_major: return write_radiance_x_major(path);
    case DecoderInput::tiff_float_orientation6: return write_tiff(path, false, true);
    case DecoderInput::tiff_float_orientation6_separate: return write_tiff(path, false, true, true);
  }
  throw std::logic_error("decoder_input: unknown input");
}

}  // namespace

const std::filesystem::path& decoder_input(DecoderInput input) {
  static std::map<DecoderInput, std::filesystem::path> made;
  if (const auto found = made.find(input); found != made.end()) return found->second;
  const auto path = scratch_directory() / fmt::format("input{}", static_cast<int>(input));
  write_input(input, path);
  return made.emplace(input, path).first->second;
}

}  // namespace wardtone::bench
