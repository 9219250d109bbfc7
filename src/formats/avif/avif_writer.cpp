// SPDX-License-Identifier: MIT
#include <avif/avif.h>
#include <fmt/format.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

#include "wardtone/core/errors.hpp"
#include "wardtone/formats/avif.hpp"

namespace wardtone::avif {
namespace {

// AV1's largest frame (its level limits aside): 65536 a side.
constexpr std::int64_t max_dimension = 65536;
// AV1's quantiser runs from 0 (lossless) to 63.
constexpr int worst_quantizer = 63;

struct ImageFree {
  void operator()(avifImage* image) const { avifImageDestroy(image); }
};
struct EncoderFree {
  void operator()(avifEncoder* encoder) const { avifEncoderDestroy(encoder); }
};

class AvifWriter final : public ImageWriter {
 public:
  AvifWriter(ByteSink& output, const WriterSettings& settings) : output_(output), settings_(settings) {
    if (settings.width <= 0 || settings.height <= 0)
      throw std::invalid_argument("AVIF writer needs a positive width and height");
    if (settings.width > max_dimension || settings.height > max_dimension)
      throw LimitExceeded(output.name(), fmt::format("an AVIF picture is at most {} pixels a side", max_dimension));
    if (settings.bits != 8 && settings.bits != 10 && settings.bits != 12)
      throw Unsupported(output.name(), "AVIF output is 8, 10 or 12 bits per channel");
    if (settings.quality < 0 || settings.quality > 100 || settings.speed < 0 || settings.speed > 10)
      throw std::invalid_argument("AVIF quality must be 0 to 100 and speed 0 to 10");
    image_.reset(avifImageCreate(static_cast<std::uint32_t>(settings.width), static_cast<std::uint32_t>(settings.height),
                                 static_cast<std::uint32_t>(settings.bits), AVIF_PIXEL_FORMAT_YUV444));
    if (!image_) throw std::bad_alloc();
    image_->yuvRange = AVIF_RANGE_FULL;
    image_->matrixCoefficients = AVIF_MATRIX_COEFFICIENTS_IDENTITY;
    image_->colorPrimaries = settings.primaries;
    image_->transferCharacteristics = settings.transfer;
    if (!settings.icc_profile.empty())
      avifImageSetProfileICC(image_.get(), settings.icc_profile.data(), settings.icc_profile.size());
    if (avifImageAllocatePlanes(image_.get(), AVIF_PLANES_YUV) != AVIF_RESULT_OK) throw std::bad_alloc();
  }

  SampleType sample_type() const override { return settings_.bits == 8 ? SampleType::uint8 : SampleType::uint16; }

  void write_row(std::span<const std::byte> row) override {
    if (finished_) throw std::logic_error("AVIF writer: write_row after finish()");
    if (row_ >= settings_.height) throw std::logic_error("AVIF writer: more rows than the picture's height");
    const auto width = static_cast<std::size_t>(settings_.width);
    const std::size_t sample_bytes = settings_.bits == 8 ? 1 : 2;
    if (row.size() != width * 3 * sample_bytes) throw std::invalid_argument("AVIF writer: a row must hold width * 3 samples");
    if (sample_bytes == 1)
      scatter(reinterpret_cast<const std::uint8_t*>(row.data()), width);
    else
      scatter(reinterpret_cast<const std::uint16_t*>(row.data()), width);
    ++row_;
  }

  void finish() override {
    if (finished_) throw std::logic_error("AVIF writer: finish() twice");
    if (row_ != settings_.height)
      throw std::logic_error(fmt::format("AVIF writer: finish() after {} of {} rows", row_, settings_.height));
    std::unique_ptr<avifEncoder, EncoderFree> encoder(avifEncoderCreate());
    if (!encoder) throw std::bad_alloc();
    const int quantizer =
        static_cast<int>(std::lround((100 - settings_.quality) * static_cast<double>(worst_quantizer) / 100.0));
    encoder->minQuantizer = encoder->maxQuantizer = quantizer;
    encoder->speed = settings_.speed;
    avifRWData encoded = AVIF_DATA_EMPTY;
    const avifResult result = avifEncoderWrite(encoder.get(), image_.get(), &encoded);
    if (result != AVIF_RESULT_OK) {
      std::string detail = encoder->diag.error;
      throw IoError(output_.name(),
                    fmt::format("AVIF encoder: {}{}{}", avifResultToString(result), detail.empty() ? "" : ": ", detail));
    }
    try {
      output_.write(encoded.data, encoded.size);
    } catch (...) {
      avifRWDataFree(&encoded);
      throw;
    }
    avifRWDataFree(&encoded);
    image_.reset();
    finished_ = true;
  }

 private:
  // The identity matrix puts G in Y, B in U (Cb) and R in V (Cr).
  template <typename Sample>
  void scatter(const Sample* samples, std::size_t width) {
    const auto y = static_cast<std::size_t>(row_);
    auto* luma = reinterpret_cast<Sample*>(image_->yuvPlanes[AVIF_CHAN_Y] + y * image_->yuvRowBytes[AVIF_CHAN_Y]);
    auto* cb = reinterpret_cast<Sample*>(image_->yuvPlanes[AVIF_CHAN_U] + y * image_->yuvRowBytes[AVIF_CHAN_U]);
    auto* cr = reinterpret_cast<Sample*>(image_->yuvPlanes[AVIF_CHAN_V] + y * image_->yuvRowBytes[AVIF_CHAN_V]);
    for (std::size_t x = 0; x < width; ++x) {
      cr[x] = samples[3 * x];
      luma[x] = samples[3 * x + 1];
      cb[x] = samples[3 * x + 2];
    }
  }

  ByteSink& output_;
  WriterSettings settings_;
  std::unique_ptr<avifImage, ImageFree> image_;
  std::int64_t row_ = 0;
  bool finished_ = false;
};

}  // namespace

#if WARDTONE_IN_MODULE
// The module's one entry (avif_loader.cpp finds it with dlsym): a C name,
// since a mangled one would have to be spelled out there.
extern "C" ImageWriter* wardtone_avif_make_writer(ByteSink& output, const WriterSettings& settings) {
  return std::make_unique<AvifWriter>(output, settings).release();
}
#else
std::unique_ptr<ImageWriter> make_writer(ByteSink& output, const WriterSettings& settings) {
  return std::make_unique<AvifWriter>(output, settings);
}
#endif

}  // namespace wardtone::avif
