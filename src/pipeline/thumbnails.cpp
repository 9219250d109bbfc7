// SPDX-License-Identifier: MIT
#include "pipeline/thumbnails.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "formats/png/png_display.hpp"
#include "pipeline/pixel_adjustment.hpp"
#include "wardtone/formats/png.hpp"
#include "wardtone/io/byte_sink.hpp"

namespace wardtone {
namespace {

constexpr std::int64_t max_embedded_side = 16384;

bool usable(float value) { return std::isfinite(value); }

}  // namespace

std::string encode_png_rgb(std::int64_t width, std::int64_t height, int bits, const TransferFunction& transfer,
                           std::span<const std::uint16_t> samples, const Primaries& primaries) {
  if (width <= 0 || height <= 0 || width > max_embedded_side || height > max_embedded_side)
    throw std::invalid_argument("encode_png_rgb: the size must be 1 to 16384 pixels a side");
  if (bits != 8 && bits != 16) throw std::invalid_argument("encode_png_rgb: bits must be 8 or 16");
  if (transfer.kind == TransferFunction::Kind::gamma && !(std::isfinite(transfer.gamma) && transfer.gamma > 0.0))
    throw std::invalid_argument("encode_png_rgb: gamma must be finite and positive");
  const auto count = static_cast<std::size_t>(width * height * 3);
  if (samples.size() != count) throw std::invalid_argument("encode_png_rgb: need width * height * 3 samples");
  const std::uint32_t max_code = (1u << bits) - 1u;

  for (std::uint16_t code : samples)
    if (code > max_code) throw std::invalid_argument("encode_png_rgb: a code is out of range for the bit depth");

  // The file writer's encoder, into memory: embedded pictures are small and
  // travel as base64 in the page, so the smallest file is worth the time.
  MemorySink sink;
  png::WriterSettings settings;
  settings.width = width;
  settings.height = height;
  settings.bits = bits;
  DisplayEncoding display;
  display.transfer = transfer;
  display.bits = bits;
  display.primaries = primaries;
  png::describe_display(settings, display);
  settings.compression_level = 9;
  auto writer = png::make_writer(sink, settings);
  const auto row_samples = static_cast<std::size_t>(width) * 3;
  std::vector<std::uint8_t> row8(bits == 8 ? row_samples : 0);
  for (std::size_t y = 0; y < static_cast<std::size_t>(height); ++y) {
    auto row = samples.subspan(y * row_samples, row_samples);
    if (bits == 16) {
      writer->write_row(std::as_bytes(row));
    } else {
      std::copy(row.begin(), row.end(), row8.begin());
      writer->write_row(std::as_bytes(std::span(row8)));
    }
  }
  writer->finish();
  return std::move(sink.bytes());
}

ThumbnailCollector::ThumbnailCollector(std::int64_t width, std::int64_t height, int max_side)
    : width_(width), height_(height) {
  if (width <= 0 || height <= 0) throw std::invalid_argument("ThumbnailCollector: the picture size must be positive");
  if (max_side < 1) throw std::invalid_argument("ThumbnailCollector: max_side must be at least 1");
  const std::int64_t long_side = std::max(width, height);
  factor_ = (long_side + max_side - 1) / max_side;
  thumb_width_ = (width + factor_ - 1) / factor_;
  thumb_height_ = (height + factor_ - 1) / factor_;
  const auto columns = static_cast<std::size_t>(thumb_width_);
  band_stored_.assign(columns * 3, 0.0);
  band_luminance_.assign(columns, 0.0);
  band_valid_.assign(columns, 0);
  stored_.reserve(columns * static_cast<std::size_t>(thumb_height_) * 3);
  luminance_.reserve(columns * static_cast<std::size_t>(thumb_height_));
}

void ThumbnailCollector::observe(const RenderedRow& row) {
  if (finished_) throw std::logic_error("ThumbnailCollector: a row after finish()");
  if (row.y != next_row_) throw std::logic_error("ThumbnailCollector: rows must come in order");
  const auto width = static_cast<std::size_t>(width_);
  if (row.stored.size() != width * 3 || row.luminance.size() != width)
    throw std::invalid_argument("ThumbnailCollector: a row of the wrong width");
  for (std::size_t x = 0; x < width; ++x) {
    const float r = row.stored[3 * x], g = row.stored[3 * x + 1], b = row.stored[3 * x + 2];
    const double l = row.luminance[x];
    if (!(usable(r) && usable(g) && usable(b) && std::isfinite(l))) continue;
    const std::size_t column = x / static_cast<std::size_t>(factor_);
    band_stored_[3 * column] += r;
    band_stored_[3 * column + 1] += g;
    band_stored_[3 * column + 2] += b;
    band_luminance_[column] += l;
    ++band_valid_[column];
  }
  ++next_row_;
  if (next_row_ % factor_ == 0 || next_row_ == height_) flush_band();
}

void ThumbnailCollector::flush_band() {
  for (std::size_t column = 0; column < band_valid_.size(); ++column) {
    const auto valid = static_cast<double>(band_valid_[column]);
    for (std::size_t c = 0; c < 3; ++c)
      stored_.push_back(valid > 0 ? static_cast<float>(band_stored_[3 * column + c] / valid) : 0.0f);
    luminance_.push_back(valid > 0 ? band_luminance_[column] / valid : 0.0);
  }
  std::fill(band_stored_.begin(), band_stored_.end(), 0.0);
  std::fill(band_luminance_.begin(), band_luminance_.end(), 0.0);
  std::fill(band_valid_.begin(), band_valid_.end(), 0);
}

void ThumbnailCollector::finish() {
  if (next_row_ != height_) throw std::logic_error("ThumbnailCollector: finish() before the last row");
  finished_ = true;
}

std::string ThumbnailCollector::render_png(const Mapping& mapping) const {
  if (!finished_) throw std::logic_error("ThumbnailCollector: render_png() before finish()");
  const DisplayEncoding& encoding = mapping.encoding;
  const DisplayMapper mapper(mapping.to_display, encoding, mapping.scotopic);
  std::vector<std::uint16_t> codes(stored_.size());
  const auto row_samples = static_cast<std::size_t>(thumb_width_) * 3;
  // A tone curve or veil applies to the reduced pixels as to the picture's,
  // each thumbnail pixel standing where its block's centre lies.
  const detail::PixelAdjustment adjustment(mapping, true);
  std::vector<float> adjusted(adjustment.active() ? row_samples : 0);
  std::vector<double> adjusted_luminance(adjustment.active() ? static_cast<std::size_t>(thumb_width_) : 0);
  const double x_scale = static_cast<double>(width_) / static_cast<double>(thumb_width_);
  const double y_scale = static_cast<double>(height_) / static_cast<double>(thumb_height_);
  for (std::size_t y = 0; y < static_cast<std::size_t>(thumb_height_); ++y) {
    std::span<const float> row = std::span<const float>(stored_).subspan(y * row_samples, row_samples);
    if (adjustment.active()) {
      const auto width = static_cast<std::size_t>(thumb_width_);
      adjustment.apply((static_cast<double>(y) + 0.5) * y_scale - 0.5, row,
                       std::span<const double>(luminance_).subspan(y * width, width), adjusted, adjusted_luminance,
                       x_scale);
      row = adjusted;
    }
    mapper.map_row(row, std::span<std::uint16_t>(codes).subspan(y * row_samples, row_samples));
  }
  return encode_png_rgb(thumb_width_, thumb_height_, encoding.bits, encoding.transfer, codes, encoding.primaries);
}

}  // namespace wardtone
