// SPDX-License-Identifier: MIT
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "formats/radiance/radiance_detail.hpp"
#include "wardtone/formats/radiance.hpp"

namespace wardtone::radiance {
namespace {

bool same_chromaticity(const Chromaticity& a, const Chromaticity& b) { return a.x == b.x && a.y == b.y; }

bool same_primaries(const Primaries& a, const Primaries& b) {
  return same_chromaticity(a.red, b.red) && same_chromaticity(a.green, b.green) && same_chromaticity(a.blue, b.blue) &&
         same_chromaticity(a.white, b.white);
}

// Enough digits for a float to survive the text round trip.
std::string number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.9g", value);
  return text;
}

std::string header_text(const WriterSettings& settings) {
  std::string text = "#?RADIANCE\n";
  for (const std::string& line : settings.header_lines) text += line + '\n';
  if (settings.exposure != 1.0) text += "EXPOSURE=" + number(settings.exposure) + '\n';
  // XYZE channels are CIE XYZ whatever the primaries say, so none are written.
  if (!settings.xyze && !same_primaries(settings.primaries, radiance_primaries)) {
    const Primaries& p = settings.primaries;
    text += "PRIMARIES=";
    for (const Chromaticity& c : {p.red, p.green, p.blue, p.white}) text += ' ' + number(c.x) + ' ' + number(c.y);
    text += '\n';
  }
  text += settings.xyze ? "FORMAT=32-bit_rle_xyze\n" : "FORMAT=32-bit_rle_rgbe\n";
  text += "\n-Y " + std::to_string(settings.height) + " +X " + std::to_string(settings.width) + '\n';
  return text;
}

void check_settings(const WriterSettings& settings) {
  if (settings.width < 1 || settings.height < 1 || settings.width > 0x7fffffff || settings.height > 0x7fffffff)
    throw std::invalid_argument("Radiance writer: width and height must be 1 to 2^31-1");
  if (!std::isfinite(settings.exposure) || settings.exposure <= 0.0)
    throw std::invalid_argument("Radiance writer: EXPOSURE must be a positive finite number");
  for (const std::string& line : settings.header_lines)
    // An empty or multi-line entry would end the header early or smuggle lines in.
    if (line.empty() || line.find_first_of(std::string_view("\n\r\0", 3)) != std::string::npos)
      throw std::invalid_argument("Radiance writer: header lines must be non-empty single lines");
}

class RadianceWriter final : public ImageWriter {
 public:
  RadianceWriter(ByteSink& output, const WriterSettings& settings)
      : output_(output), width_(settings.width), height_(settings.height) {
    const std::string header = header_text(settings);
    output_.write(header.data(), header.size());
    pixels_.resize(static_cast<std::size_t>(width_));
    floats_.resize(static_cast<std::size_t>(width_) * 3);
    encoding_ = width_ >= detail::min_rle_width && width_ <= detail::max_rle_width ? ScanlineEncoding::new_rle
                                                                                   : ScanlineEncoding::flat;
  }

  SampleType sample_type() const override { return SampleType::float32; }

  void write_row(std::span<const std::byte> row) override {
    if (row.size() != floats_.size() * sizeof(float))
      throw std::invalid_argument("Radiance writer: a row needs width * 3 floats");
    if (rows_written_ >= height_) throw std::logic_error("Radiance writer: more rows than the height");
    // The bytes need not be float-aligned.
    std::memcpy(floats_.data(), row.data(), row.size());
    for (std::size_t i = 0; i < pixels_.size(); ++i)
      pixels_[i] = encode_rgbe(floats_[3 * i], floats_[3 * i + 1], floats_[3 * i + 2]);
    encoded_.clear();
    encode_scanline(pixels_, encoding_, encoded_);
    output_.write(encoded_.data(), encoded_.size());
    ++rows_written_;
  }

  void finish() override {
    if (rows_written_ != height_)
      throw std::logic_error("Radiance writer: " + std::to_string(rows_written_) + " rows written, the height is " +
                             std::to_string(height_));
  }

 private:
  ByteSink& output_;
  std::int64_t width_;
  std::int64_t height_;
  std::int64_t rows_written_ = 0;
  ScanlineEncoding encoding_;
  std::vector<float> floats_;
  std::vector<Rgbe> pixels_;
  std::vector<std::uint8_t> encoded_;
};

}  // namespace

std::unique_ptr<ImageWriter> make_writer(ByteSink& output, const WriterSettings& settings) {
  check_settings(settings);
  return std::make_unique<RadianceWriter>(output, settings);
}

}  // namespace wardtone::radiance
