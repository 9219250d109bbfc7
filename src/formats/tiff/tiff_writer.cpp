// SPDX-License-Identifier: MIT
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "formats/tiff/tiff_client.hpp"
#include "wardtone/core/errors.hpp"
#include "wardtone/formats/tiff.hpp"

namespace wardtone::tiff {
namespace {

using detail::Handle;

constexpr std::int64_t max_dimension = 0xffffffff;  // TIFF's LONG

// Strips of about this many uncompressed bytes: small enough that libtiff
// holds little, large enough that the per-strip overhead (offsets, zlib
// restarts) stays negligible.
constexpr std::size_t strip_bytes = std::size_t{64} << 10;

// Classic TIFF addresses 4 GiB; past about this much sample data the
// directory and its arrays might not fit below that, so BigTIFF is used.
constexpr std::uint64_t classic_limit = (std::uint64_t{1} << 32) - (std::uint64_t{64} << 20);

constexpr int deflate_level = 6;  // zlib's own default: within 10% of 9 at a third of its time

class TiffWriter final : public ImageWriter {
 public:
  TiffWriter(ByteSink& output, const WriterSettings& settings);

  SampleType sample_type() const override { return settings_.bits == 16 ? SampleType::uint16 : SampleType::uint8; }
  void write_row(std::span<const std::byte> row) override;
  void finish() override;

 private:
  void write_header();
  void require_usable(const char* operation) const;

  ByteSink& output_;
  WriterSettings settings_;
  std::size_t row_bytes_ = 0;
  std::optional<Handle> handle_;
  // libtiff's predictor differences the row in place: a copy keeps the
  // caller's row intact.
  std::vector<std::byte> scratch_;
  std::int64_t rows_written_ = 0;
  bool finished_ = false;
  bool failed_ = false;
};

TiffWriter::TiffWriter(ByteSink& output, const WriterSettings& settings) : output_(output), settings_(settings) {
  // libtiff seeks back to write the directory's offset into the header.
  if (!output_.seekable())
    throw std::invalid_argument("TIFF writer: " + output_.name() +
                                " is not seekable (libtiff seeks back; open it with OutputAccess::seekable)");
  if (settings_.width <= 0 || settings_.height <= 0)
    throw std::invalid_argument("TIFF writer needs a positive width and height");
  if (settings_.width > max_dimension || settings_.height > max_dimension)
    throw LimitExceeded(output_.name(), "a TIFF picture is at most 4294967295 pixels wide and high");
  if (settings_.bits != 8 && settings_.bits != 16)
    throw Unsupported(output_.name(), "TIFF output is 8 or 16 bits per channel");
  if (settings_.transfer.kind == TransferFunction::Kind::gamma &&
      !(std::isfinite(settings_.transfer.gamma) && settings_.transfer.gamma > 0.0))
    throw std::invalid_argument("TIFF gamma must be finite and positive");
  // TIFF's ASCII fields end at their first NUL.
  if (settings_.description.find('\0') != std::string::npos)
    throw std::invalid_argument("TIFF ImageDescription contains a NUL character");
  if (settings_.software.find('\0') != std::string::npos)
    throw std::invalid_argument("TIFF Software contains a NUL character");

  row_bytes_ = static_cast<std::size_t>(settings_.width) * 3 * static_cast<std::size_t>(settings_.bits / 8);
  scratch_.resize(row_bytes_);
  const double samples = static_cast<double>(row_bytes_) * static_cast<double>(settings_.height);
  handle_.emplace(Handle::open_output(output_, samples > static_cast<double>(classic_limit)));
  write_header();
}

void TiffWriter::write_header() {
  TIFF* tiff = handle_->get();
  Handle::Scope scope(*handle_);
  const auto rows_per_strip = static_cast<std::uint32_t>(
      std::clamp<std::int64_t>(static_cast<std::int64_t>(strip_bytes / row_bytes_), 1, settings_.height));
  const Primaries& p = settings_.primaries;
  const float white_point[2] = {static_cast<float>(p.white.x), static_cast<float>(p.white.y)};
  const float primaries[6] = {static_cast<float>(p.red.x),   static_cast<float>(p.red.y),
                              static_cast<float>(p.green.x), static_cast<float>(p.green.y),
                              static_cast<float>(p.blue.x),  static_cast<float>(p.blue.y)};
  bool ok = TIFFSetField(tiff, TIFFTAG_IMAGEWIDTH, static_cast<std::uint32_t>(settings_.width)) == 1 &&
            TIFFSetField(tiff, TIFFTAG_IMAGELENGTH, static_cast<std::uint32_t>(settings_.height)) == 1 &&
            TIFFSetField(tiff, TIFFTAG_BITSPERSAMPLE, static_cast<std::uint16_t>(settings_.bits)) == 1 &&
            TIFFSetField(tiff, TIFFTAG_SAMPLESPERPIXEL, static_cast<std::uint16_t>(3)) == 1 &&
            TIFFSetField(tiff, TIFFTAG_SAMPLEFORMAT, static_cast<std::uint16_t>(SAMPLEFORMAT_UINT)) == 1 &&
            TIFFSetField(tiff, TIFFTAG_PHOTOMETRIC, static_cast<std::uint16_t>(PHOTOMETRIC_RGB)) == 1 &&
            TIFFSetField(tiff, TIFFTAG_PLANARCONFIG, static_cast<std::uint16_t>(PLANARCONFIG_CONTIG)) == 1 &&
            TIFFSetField(tiff, TIFFTAG_ORIENTATION, static_cast<std::uint16_t>(ORIENTATION_TOPLEFT)) == 1 &&
            TIFFSetField(tiff, TIFFTAG_ROWSPERSTRIP, rows_per_strip) == 1 &&
            TIFFSetField(tiff, TIFFTAG_COMPRESSION, static_cast<std::uint16_t>(COMPRESSION_ADOBE_DEFLATE)) == 1 &&
            TIFFSetField(tiff, TIFFTAG_PREDICTOR, static_cast<std::uint16_t>(PREDICTOR_HORIZONTAL)) == 1 &&
            TIFFSetField(tiff, TIFFTAG_ZIPQUALITY, deflate_level) == 1 &&
            TIFFSetField(tiff, TIFFTAG_WHITEPOINT, white_point) == 1 &&
            TIFFSetField(tiff, TIFFTAG_PRIMARYCHROMATICITIES, primaries) == 1;

  // TransferFunction: for each code, the linear value it stands for, in
  // units of 1/65535. Identical tables for the three channels are written once.
  if (ok) {
    const std::size_t codes = std::size_t{1} << settings_.bits;
    std::vector<std::uint16_t> table(codes);
    const double top = static_cast<double>(codes - 1);
    for (std::size_t code = 0; code < codes; ++code) {
      const double linear = settings_.transfer.decode(static_cast<double>(code) / top);
      table[code] = static_cast<std::uint16_t>(std::lround(std::clamp(linear, 0.0, 1.0) * 65535.0));
    }
    ok = TIFFSetField(tiff, TIFFTAG_TRANSFERFUNCTION, table.data(), table.data(), table.data()) == 1;
  }
  if (ok && !settings_.description.empty())
    ok = TIFFSetField(tiff, TIFFTAG_IMAGEDESCRIPTION, settings_.description.c_str()) == 1;
  if (ok && !settings_.software.empty()) ok = TIFFSetField(tiff, TIFFTAG_SOFTWARE, settings_.software.c_str()) == 1;
  if (!ok) {
    failed_ = true;
    handle_->fail("cannot set up the TIFF header");
  }
}

void TiffWriter::require_usable(const char* operation) const {
  if (failed_) throw std::logic_error(std::string("TIFF writer: ") + operation + " after a failed write");
  if (finished_) throw std::logic_error(std::string("TIFF writer: ") + operation + " after finish()");
}

void TiffWriter::write_row(std::span<const std::byte> row) {
  require_usable("write_row");
  if (rows_written_ >= settings_.height) throw std::logic_error("TIFF writer: more rows than the picture's height");
  if (row.size() != row_bytes_) throw std::invalid_argument("TIFF writer: a row must hold width * 3 samples");
  std::memcpy(scratch_.data(), row.data(), row_bytes_);
  Handle::Scope scope(*handle_);
  handle_->state().clear_error();
  if (TIFFWriteScanline(handle_->get(), scratch_.data(), static_cast<std::uint32_t>(rows_written_), 0) != 1) {
    failed_ = true;
    handle_->fail("cannot write row " + std::to_string(rows_written_ + 1));
  }
  ++rows_written_;
}

void TiffWriter::finish() {
  require_usable("finish");
  if (rows_written_ != settings_.height)
    throw std::logic_error("TIFF writer: finish() after " + std::to_string(rows_written_) + " of " +
                           std::to_string(settings_.height) + " rows");
  try {
    handle_->close_output();
  } catch (...) {
    failed_ = true;
    throw;
  }
  finished_ = true;
}

}  // namespace

#if WARDTONE_IN_MODULE
// The module's writer entry, found by tiff_loader.cpp.
extern "C" ImageWriter* wardtone_tiff_make_writer(ByteSink& output, const WriterSettings& settings) {
  return std::make_unique<TiffWriter>(output, settings).release();
}
#else
std::unique_ptr<ImageWriter> make_writer(ByteSink& output, const WriterSettings& settings) {
  return std::make_unique<TiffWriter>(output, settings);
}
#endif

}  // namespace wardtone::tiff
