// SPDX-License-Identifier: MIT
#include "wardtone/pipeline/thumbnails.hpp"

#include <png.h>

#include <algorithm>
#include <cmath>
#include <csetjmp>
#include <cstdio>
#include <new>
#include <stdexcept>

namespace wardtone {
namespace {

constexpr std::int64_t max_embedded_side = 16384;

// cHRM of sRGB / Rec.709 primaries with D65 white, in PNG's units of 1e-5,
// as the file writer (src/formats/png) writes them.
constexpr png_fixed_point srgb_white_x = 31270, srgb_white_y = 32900;
constexpr png_fixed_point srgb_red_x = 64000, srgb_red_y = 33000;
constexpr png_fixed_point srgb_green_x = 30000, srgb_green_y = 60000;
constexpr png_fixed_point srgb_blue_x = 15000, srgb_blue_y = 6000;

// Everything libpng's callbacks and the setjmp frame touch. Trivially
// destructible, because longjmp skips destructors; the output grows in a
// buffer owned elsewhere and reached through a pointer.
struct MemoryWrite {
  png_structp png = nullptr;
  png_infop info = nullptr;
  std::string* out = nullptr;
  bool out_of_memory = false;
  png_uint_32 width = 0, height = 0;
  int bits = 8;
  TransferFunction::Kind kind = TransferFunction::Kind::srgb;
  double gamma = 2.2;
  png_bytepp rows = nullptr;
  char message[256] = {};
};

void on_write(png_structp png, png_bytep data, png_size_t length) {
  auto* state = static_cast<MemoryWrite*>(png_get_io_ptr(png));
  // An exception must not unwind through libpng's C frames: report it as a
  // libpng error instead.
  try {
    state->out->append(reinterpret_cast<const char*>(data), length);
  } catch (const std::bad_alloc&) {
    state->out_of_memory = true;
    png_error(png, "out of memory");
  }
}

void on_flush(png_structp) {}

[[noreturn]] void on_error(png_structp png, png_const_charp message) {
  auto* state = static_cast<MemoryWrite*>(png_get_error_ptr(png));
  std::snprintf(state->message, sizeof state->message, "%s", message != nullptr ? message : "unknown error");
  png_longjmp(png, 1);
}

void on_warning(png_structp, png_const_charp) {}

// The only frame that calls setjmp; it holds no C++ object.
bool write_under_setjmp(MemoryWrite& state) {
  if (setjmp(png_jmpbuf(state.png))) return false;
  png_structp png = state.png;
  png_infop info = state.info;
  png_set_IHDR(png, info, state.width, state.height, state.bits, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  if (state.kind == TransferFunction::Kind::srgb) {
    png_set_sRGB_gAMA_and_cHRM(png, info, PNG_sRGB_INTENT_PERCEPTUAL);
  } else {
    const double exponent = state.kind == TransferFunction::Kind::gamma ? 1.0 / state.gamma : 1.0;
    const double fixed = std::clamp(std::round(exponent * PNG_FP_1), 16.0, 625000000.0);
    png_set_gAMA_fixed(png, info, static_cast<png_fixed_point>(fixed));
    png_set_cHRM_fixed(png, info, srgb_white_x, srgb_white_y, srgb_red_x, srgb_red_y, srgb_green_x, srgb_green_y,
                       srgb_blue_x, srgb_blue_y);
  }
  // Embedded pictures are small and travel as base64 in the page: the
  // smallest file is worth the (tiny) time.
  png_set_compression_level(png, 9);
  png_write_info(png, info);
  png_write_image(png, state.rows);
  png_write_end(png, info);
  return true;
}

struct WriteStructs {
  WriteStructs() = default;
  WriteStructs(const WriteStructs&) = delete;
  WriteStructs& operator=(const WriteStructs&) = delete;
  ~WriteStructs() { png_destroy_write_struct(&png, &info); }
  png_structp png = nullptr;
  png_infop info = nullptr;
};

bool usable(float value) { return std::isfinite(value); }

}  // namespace

std::string encode_png_rgb(std::int64_t width, std::int64_t height, int bits, const TransferFunction& transfer,
                           std::span<const std::uint16_t> samples) {
  if (width <= 0 || height <= 0 || width > max_embedded_side || height > max_embedded_side)
    throw std::invalid_argument("encode_png_rgb: the size must be 1 to 16384 pixels a side");
  if (bits != 8 && bits != 16) throw std::invalid_argument("encode_png_rgb: bits must be 8 or 16");
  if (transfer.kind == TransferFunction::Kind::gamma && !(std::isfinite(transfer.gamma) && transfer.gamma > 0.0))
    throw std::invalid_argument("encode_png_rgb: gamma must be finite and positive");
  const auto count = static_cast<std::size_t>(width * height * 3);
  if (samples.size() != count) throw std::invalid_argument("encode_png_rgb: need width * height * 3 samples");
  const std::uint32_t max_code = (1u << bits) - 1u;

  // PNG stores 16-bit samples big-endian; libpng writes the bytes as given.
  const std::size_t bytes_per_sample = bits == 16 ? 2 : 1;
  std::vector<png_byte> pixels(count * bytes_per_sample);
  for (std::size_t i = 0; i < count; ++i) {
    if (samples[i] > max_code) throw std::invalid_argument("encode_png_rgb: a code is out of range for the bit depth");
    if (bits == 16) {
      pixels[2 * i] = static_cast<png_byte>(samples[i] >> 8);
      pixels[2 * i + 1] = static_cast<png_byte>(samples[i] & 0xff);
    } else {
      pixels[i] = static_cast<png_byte>(samples[i]);
    }
  }
  const std::size_t row_bytes = static_cast<std::size_t>(width) * 3 * bytes_per_sample;
  std::vector<png_bytep> rows(static_cast<std::size_t>(height));
  for (std::size_t y = 0; y < rows.size(); ++y) rows[y] = pixels.data() + y * row_bytes;

  std::string out;
  MemoryWrite state;
  state.out = &out;
  state.width = static_cast<png_uint_32>(width);
  state.height = static_cast<png_uint_32>(height);
  state.bits = bits;
  state.kind = transfer.kind;
  state.gamma = transfer.gamma;
  state.rows = rows.data();

  WriteStructs structs;
  structs.png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &state, on_error, on_warning);
  if (structs.png == nullptr) throw std::bad_alloc();
  structs.info = png_create_info_struct(structs.png);
  if (structs.info == nullptr) throw std::bad_alloc();
  state.png = structs.png;
  state.info = structs.info;
  png_set_write_fn(structs.png, &state, on_write, on_flush);
  if (!write_under_setjmp(state)) {
    if (state.out_of_memory) throw std::bad_alloc();
    throw std::runtime_error(std::string("encode_png_rgb: libpng: ") + state.message);
  }
  return out;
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

std::string ThumbnailCollector::render_png(const Mat3& to_display, const DisplayEncoding& encoding) const {
  if (!finished_) throw std::logic_error("ThumbnailCollector: render_png() before finish()");
  const DisplayMapper mapper(to_display, encoding);
  std::vector<std::uint16_t> codes(stored_.size());
  const auto row_samples = static_cast<std::size_t>(thumb_width_) * 3;
  for (std::size_t y = 0; y < static_cast<std::size_t>(thumb_height_); ++y)
    mapper.map_row(std::span<const float>(stored_).subspan(y * row_samples, row_samples),
                   std::span<std::uint16_t>(codes).subspan(y * row_samples, row_samples));
  return encode_png_rgb(thumb_width_, thumb_height_, encoding.bits, encoding.transfer, codes);
}

}  // namespace wardtone
