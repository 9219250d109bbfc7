// SPDX-License-Identifier: MIT
#include <fmt/format.h>
#include <jxl/encode.h>
#include <jxl/encode_cxx.h>

#include <cmath>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "formats/cicp.hpp"
#include "wardtone/core/errors.hpp"
#include "wardtone/formats/jxl.hpp"

namespace wardtone::jxl {
namespace {

constexpr std::size_t output_piece = 64 * 1024;

// cjxl's mapping of its quality scale to a Butteraugli distance, written out
// because libjxl 0.7 has no JxlEncoderDistanceFromQuality (0.9 adds it).
float distance_of(int quality) {
  if (quality >= 30) return static_cast<float>(0.1 + (100 - quality) * 0.09);
  return static_cast<float>(6.4 + std::pow(2.5, (30 - quality) / 5.0) / 6.25);
}

JxlColorEncoding colour_encoding(const DisplayEncoding& encoding, const std::string& subject) {
  JxlColorEncoding colour{};
  colour.color_space = JXL_COLOR_SPACE_RGB;
  colour.rendering_intent = JXL_RENDERING_INTENT_RELATIVE;
  const Primaries& p = encoding.primaries;
  if (detail::same_primaries(p, srgb_primaries)) {
    colour.primaries = JXL_PRIMARIES_SRGB;
  } else if (detail::same_primaries(p, bt2020_primaries)) {
    colour.primaries = JXL_PRIMARIES_2100;
  } else if (detail::same_primaries(p, display_p3_primaries)) {
    colour.primaries = JXL_PRIMARIES_P3;  // with the D65 white below: Display P3
  } else {
    colour.primaries = JXL_PRIMARIES_CUSTOM;
    colour.primaries_red_xy[0] = p.red.x, colour.primaries_red_xy[1] = p.red.y;
    colour.primaries_green_xy[0] = p.green.x, colour.primaries_green_xy[1] = p.green.y;
    colour.primaries_blue_xy[0] = p.blue.x, colour.primaries_blue_xy[1] = p.blue.y;
  }
  if (p.white.x == srgb_primaries.white.x && p.white.y == srgb_primaries.white.y) {
    colour.white_point = JXL_WHITE_POINT_D65;
  } else {
    colour.white_point = JXL_WHITE_POINT_CUSTOM;
    colour.white_point_xy[0] = p.white.x, colour.white_point_xy[1] = p.white.y;
  }
  switch (encoding.transfer.kind) {
    case TransferFunction::Kind::srgb: colour.transfer_function = JXL_TRANSFER_FUNCTION_SRGB; break;
    case TransferFunction::Kind::linear: colour.transfer_function = JXL_TRANSFER_FUNCTION_LINEAR; break;
    case TransferFunction::Kind::pq: colour.transfer_function = JXL_TRANSFER_FUNCTION_PQ; break;
    case TransferFunction::Kind::hlg: colour.transfer_function = JXL_TRANSFER_FUNCTION_HLG; break;
    case TransferFunction::Kind::gamma:
      // JPEG XL's gamma is the encoding exponent, at most 1.
      if (!(encoding.transfer.gamma >= 1.0)) throw Unsupported(subject, "JPEG XL holds gammas of 1 and above");
      colour.transfer_function = JXL_TRANSFER_FUNCTION_GAMMA;
      colour.gamma = 1.0 / encoding.transfer.gamma;
      break;
  }
  return colour;
}

class JxlWriter final : public ImageWriter {
 public:
  JxlWriter(ByteSink& output, const WriterSettings& settings) : output_(output), settings_(settings) {
    if (settings.width <= 0 || settings.height <= 0 || settings.width > 0xffffffffLL || settings.height > 0xffffffffLL)
      throw std::invalid_argument("JPEG XL writer needs a width and height of 1 to 2^32 - 1");
    if (settings.bits != 8 && settings.bits != 16) throw Unsupported(output.name(), "JPEG XL output is 8 or 16 bits here");
    if (settings.quality < 0 || settings.quality > 100 || settings.effort < 1 || settings.effort > 9)
      throw std::invalid_argument("JPEG XL quality must be 0 to 100 and effort 1 to 9");
    if (settings.encoding.icc_profile.empty()) colour_ = colour_encoding(settings.encoding, output.name());
    row_bytes_ = static_cast<std::size_t>(settings.width) * 3 * (settings.bits / 8);
    pixels_.reserve(row_bytes_ * static_cast<std::size_t>(settings.height));
  }

  SampleType sample_type() const override { return settings_.bits == 8 ? SampleType::uint8 : SampleType::uint16; }

  void write_row(std::span<const std::byte> row) override {
    if (finished_) throw std::logic_error("JPEG XL writer: write_row after finish()");
    if (rows_ >= settings_.height) throw std::logic_error("JPEG XL writer: more rows than the picture's height");
    if (row.size() != row_bytes_) throw std::invalid_argument("JPEG XL writer: a row must hold width * 3 samples");
    const std::size_t at = pixels_.size();
    pixels_.resize(at + row.size());
    std::memcpy(pixels_.data() + at, row.data(), row.size());
    ++rows_;
  }

  void finish() override {
    if (finished_) throw std::logic_error("JPEG XL writer: finish() twice");
    if (rows_ != settings_.height)
      throw std::logic_error(fmt::format("JPEG XL writer: finish() after {} of {} rows", rows_, settings_.height));
    JxlEncoderPtr encoder = JxlEncoderMake(nullptr);
    if (!encoder) throw std::bad_alloc();
    const bool lossless = settings_.quality == 100;
    JxlBasicInfo info;
    JxlEncoderInitBasicInfo(&info);
    info.xsize = static_cast<std::uint32_t>(settings_.width);
    info.ysize = static_cast<std::uint32_t>(settings_.height);
    info.bits_per_sample = static_cast<std::uint32_t>(settings_.bits);
    info.num_color_channels = 3;
    info.uses_original_profile = lossless ? JXL_TRUE : JXL_FALSE;
    check(JxlEncoderSetBasicInfo(encoder.get(), &info), encoder.get(), "basic info");
    const std::vector<std::uint8_t>& profile = settings_.encoding.icc_profile;
    if (profile.empty())
      check(JxlEncoderSetColorEncoding(encoder.get(), &colour_), encoder.get(), "colour encoding");
    else  // a measured display: its own profile
      check(JxlEncoderSetICCProfile(encoder.get(), profile.data(), profile.size()), encoder.get(), "ICC profile");
    JxlEncoderFrameSettings* frame = JxlEncoderFrameSettingsCreate(encoder.get(), nullptr);
    check(JxlEncoderFrameSettingsSetOption(frame, JXL_ENC_FRAME_SETTING_EFFORT, settings_.effort), encoder.get(),
          "effort");
    if (lossless)
      check(JxlEncoderSetFrameLossless(frame, JXL_TRUE), encoder.get(), "lossless");
    else
      check(JxlEncoderSetFrameDistance(frame, distance_of(settings_.quality)), encoder.get(), "distance");
    const JxlPixelFormat format{3, settings_.bits == 8 ? JXL_TYPE_UINT8 : JXL_TYPE_UINT16, JXL_NATIVE_ENDIAN, 0};
    check(JxlEncoderAddImageFrame(frame, &format, pixels_.data(), pixels_.size()), encoder.get(), "frame");
    std::vector<std::byte>().swap(pixels_);  // libjxl holds its own copy now
    JxlEncoderCloseInput(encoder.get());

    std::vector<std::uint8_t> piece(output_piece);
    for (;;) {
      std::uint8_t* next = piece.data();
      std::size_t available = piece.size();
      const JxlEncoderStatus status = JxlEncoderProcessOutput(encoder.get(), &next, &available);
      output_.write(piece.data(), piece.size() - available);
      if (status == JXL_ENC_SUCCESS) break;
      if (status != JXL_ENC_NEED_MORE_OUTPUT) check(status, encoder.get(), "encoding");
    }
    finished_ = true;
  }

 private:
  void check(JxlEncoderStatus status, JxlEncoder* encoder, const char* step) const {
    if (status == JXL_ENC_SUCCESS) return;
    throw IoError(output_.name(),
                  fmt::format("JPEG XL encoder: {} failed (error {})", step, static_cast<int>(JxlEncoderGetError(encoder))));
  }

  ByteSink& output_;
  WriterSettings settings_;
  JxlColorEncoding colour_{};
  std::size_t row_bytes_ = 0;
  std::vector<std::byte> pixels_;
  std::int64_t rows_ = 0;
  bool finished_ = false;
};

}  // namespace

#if WARDTONE_IN_MODULE
// The module's one entry (jxl_loader.cpp finds it with dlsym): a C name,
// since a mangled one would have to be spelled out there.
extern "C" ImageWriter* wardtone_jxl_make_writer(ByteSink& output, const WriterSettings& settings) {
  return std::make_unique<JxlWriter>(output, settings).release();
}
#else
std::unique_ptr<ImageWriter> make_writer(ByteSink& output, const WriterSettings& settings) {
  return std::make_unique<JxlWriter>(output, settings);
}
#endif

}  // namespace wardtone::jxl
