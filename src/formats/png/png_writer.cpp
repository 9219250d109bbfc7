// SPDX-License-Identifier: MIT
#include <fmt/format.h>
#include <png.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <csetjmp>
#include <cstdint>
#include <exception>
#include <limits>
#include <new>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "formats/png/image_data_encoder.hpp"
#include "wardtone/core/errors.hpp"
#include "wardtone/formats/png.hpp"

namespace wardtone::png {
namespace {

// PNG stores dimensions as 31-bit unsigned values.
constexpr std::int64_t max_dimension = 0x7fffffff;

// cHRM of sRGB / Rec.709 primaries with D65 white, in PNG's units of 1e-5.
constexpr png_fixed_point srgb_white_x = 31270, srgb_white_y = 32900;
constexpr png_fixed_point srgb_red_x = 64000, srgb_red_y = 33000;
constexpr png_fixed_point srgb_green_x = 30000, srgb_green_y = 60000;
constexpr png_fixed_point srgb_blue_x = 15000, srgb_blue_y = 6000;

// tEXt keywords (PNG 11.3.4.3): 1 to 79 printable Latin-1 characters, no
// leading, trailing or doubled spaces. libpng would stop with a less
// helpful message in the middle of the header; this says which key is wrong.
bool valid_keyword(const std::string& key) {
  if (key.empty() || key.size() > 79 || key.front() == ' ' || key.back() == ' ') return false;
  for (std::size_t i = 0; i < key.size(); ++i) {
    auto c = static_cast<unsigned char>(key[i]);
    if (!((c >= 32 && c <= 126) || c >= 161)) return false;
    if (c == ' ' && key[i + 1] == ' ') return false;
  }
  return true;
}

// tEXt holds Latin-1; text with any byte outside ASCII is taken to be UTF-8
// (paths, user strings) and goes into iTXt, which is defined as UTF-8.
bool plain_ascii(const std::string& text) {
  for (char c : text)
    if (static_cast<unsigned char>(c) >= 128) return false;
  return true;
}

// Owns libpng's structures, so that they are released even when the
// writer's constructor throws.
struct WriteStructs {
  WriteStructs() = default;
  WriteStructs(const WriteStructs&) = delete;
  WriteStructs& operator=(const WriteStructs&) = delete;
  ~WriteStructs() { png_destroy_write_struct(&png, &info); }
  png_structp png = nullptr;
  png_infop info = nullptr;
};

class PngWriter final : public ImageWriter {
 public:
  PngWriter(ByteSink& output, const WriterSettings& settings);
  PngWriter(const PngWriter&) = delete;
  PngWriter& operator=(const PngWriter&) = delete;

  SampleType sample_type() const override { return settings_.bits == 16 ? SampleType::uint16 : SampleType::uint8; }
  void write_row(std::span<const std::byte> row) override;
  void write_rows(std::span<const std::byte> rows, std::size_t count) override;
  void finish() override;

 private:
  // libpng's calls that may png_error(), each run under setjmp. The bodies
  // hold only trivially destructible locals, because longjmp skips
  // destructors: no C++ object may live across a libpng call.
  // libpng writes the signature and the header chunks; the image data and
  // the end go past it (see image_data_encoder.hpp).
  static void write_header_body(PngWriter& self);
  static void write_transfer_chunks(png_structp png, png_infop info, const TransferFunction& transfer);
  void run_protected(void (*body)(PngWriter&));
  template <typename Write>
  void guarded(const char* operation, Write&& write);

  static void on_write(png_structp png, png_bytep data, png_size_t length);
  static void on_flush(png_structp) {}
  [[noreturn]] static void on_error(png_structp png, png_const_charp message);
  static void on_warning(png_structp, png_const_charp) {}

  void require_usable(const char* operation) const;

  ByteSink& output_;
  WriterSettings settings_;
  WriteStructs structs_;

  // Owned copies that libpng's png_text points into while the header is written.
  std::vector<std::string> text_keys_;
  std::vector<std::string> text_values_;
  std::vector<png_text> text_chunks_;

  std::optional<detail::ImageDataEncoder> image_data_;
  std::size_t row_bytes_ = 0;
  std::int64_t rows_written_ = 0;
  bool finished_ = false;
  bool failed_ = false;

  // What stopped libpng: an exception from the sink (rethrown as it is) or
  // libpng's own message.
  std::exception_ptr callback_exception_;
  std::string error_message_;
};

// The only frame that calls setjmp. Nothing here has a destructor, so the
// longjmp from on_error() back into it skips no C++ cleanup.
bool call_under_setjmp(png_structp png, void (*body)(PngWriter&), PngWriter& self) {
  if (setjmp(png_jmpbuf(png))) return false;
  body(self);
  return true;
}

PngWriter::PngWriter(ByteSink& output, const WriterSettings& settings) : output_(output), settings_(settings) {
  if (settings_.width <= 0 || settings_.height <= 0)
    throw std::invalid_argument("PNG writer needs a positive width and height");
  if (settings_.width > max_dimension || settings_.height > max_dimension)
    throw LimitExceeded(output_.name(), "a PNG picture is at most 2147483647 pixels wide and high");
  // One row is the smallest piece that is compressed on its own; zlib takes
  // at most 4 GiB in one call and an IDAT chunk holds at most 2 GiB.
  if (settings_.width > detail::ImageDataEncoder::max_row_pixels(settings_.bits / 8))
    throw LimitExceeded(output_.name(), fmt::format("a PNG row is at most {} pixels wide here",
                                                    detail::ImageDataEncoder::max_row_pixels(settings_.bits / 8)));
  if (settings_.bits != 8 && settings_.bits != 16)
    throw Unsupported(output_.name(), "PNG output is 8 or 16 bits per channel");
  if (settings_.compression_level < 0 || settings_.compression_level > 9)
    throw std::invalid_argument("PNG compression level must be 0 to 9");
  if (settings_.transfer.kind == TransferFunction::Kind::gamma &&
      !(std::isfinite(settings_.transfer.gamma) && settings_.transfer.gamma > 0.0))
    throw std::invalid_argument("PNG gamma must be finite and positive");
  for (const auto& [key, value] : settings_.text) {
    if (!valid_keyword(key)) throw std::invalid_argument("not a valid PNG text keyword: \"" + key + "\"");
    if (value.find('\0') != std::string::npos)
      throw std::invalid_argument("PNG text for \"" + key + "\" contains a NUL character");
  }

  row_bytes_ = static_cast<std::size_t>(settings_.width) * 3 * (settings_.bits / 8);
  text_chunks_.reserve(settings_.text.size());
  for (const auto& [key, value] : settings_.text) {
    text_keys_.push_back(key);
    text_values_.push_back(value);
  }
  for (std::size_t i = 0; i < text_keys_.size(); ++i) {
    png_text chunk{};
    chunk.compression = plain_ascii(text_values_[i]) ? PNG_TEXT_COMPRESSION_NONE : PNG_ITXT_COMPRESSION_NONE;
    chunk.key = text_keys_[i].data();
    chunk.text = text_values_[i].data();
    chunk.text_length = text_values_[i].size();
    text_chunks_.push_back(chunk);
  }

  structs_.png = png_create_write_struct(PNG_LIBPNG_VER_STRING, this, on_error, on_warning);
  if (structs_.png == nullptr) throw std::bad_alloc();
  structs_.info = png_create_info_struct(structs_.png);
  if (structs_.info == nullptr) throw std::bad_alloc();
  png_set_write_fn(structs_.png, this, on_write, on_flush);
  run_protected(write_header_body);
  image_data_.emplace(output_, settings_.width, settings_.height, settings_.bits / 8, settings_.compression_level);
}

void PngWriter::write_header_body(PngWriter& self) {
  png_structp png = self.structs_.png;
  png_infop info = self.structs_.info;
  const WriterSettings& settings = self.settings_;

  // libpng's default limit of 1,000,000 pixels guards readers against hostile
  // files; a writer only needs PNG's own limit.
  png_set_user_limits(png, static_cast<png_uint_32>(max_dimension), static_cast<png_uint_32>(max_dimension));
  png_set_IHDR(png, info, static_cast<png_uint_32>(settings.width), static_cast<png_uint_32>(settings.height),
               settings.bits, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);

  if (!settings.icc_profile.empty()) {
    png_set_iCCP(png, info, "wardtone display", PNG_COMPRESSION_TYPE_BASE, settings.icc_profile.data(),
                 static_cast<png_uint_32>(settings.icc_profile.size()));
  } else if (!settings.cicp) {
    write_transfer_chunks(png, info, settings.transfer);
  }
  if (!self.text_chunks_.empty())
    png_set_text(png, info, self.text_chunks_.data(), static_cast<int>(self.text_chunks_.size()));

  png_write_info(png, info);
  // libpng 1.6.39 has no cICP of its own; the chunk only has to come before
  // the image data, and decoders that know it take it over every other
  // colour chunk (PNG third edition, 11.3.2.6).
  if (settings.cicp) {
    static constexpr png_byte name[5] = {'c', 'I', 'C', 'P', '\0'};
    png_write_chunk(png, name, settings.cicp->data(), settings.cicp->size());
  }
}

void PngWriter::write_transfer_chunks(png_structp png, png_infop info, const TransferFunction& transfer) {
  switch (transfer.kind) {
    case TransferFunction::Kind::srgb:
      // sRGB with the gAMA 45455 and cHRM that PNG 11.3.3.5 recommends for
      // decoders that do not know sRGB.
      png_set_sRGB_gAMA_and_cHRM(png, info, PNG_sRGB_INTENT_PERCEPTUAL);
      break;
    case TransferFunction::Kind::gamma:
    case TransferFunction::Kind::linear: {
      // gAMA holds the encoding exponent 1/G times 100000, within the range
      // libpng accepts (gamma 0.00016 to 6250; beyond, it would stop).
      double exponent = transfer.kind == TransferFunction::Kind::gamma ? 1.0 / transfer.gamma : 1.0;
      double fixed = std::clamp(std::round(exponent * PNG_FP_1), 16.0, 625000000.0);
      png_set_gAMA_fixed(png, info, static_cast<png_fixed_point>(fixed));
      png_set_cHRM_fixed(png, info, srgb_white_x, srgb_white_y, srgb_red_x, srgb_red_y, srgb_green_x, srgb_green_y,
                         srgb_blue_x, srgb_blue_y);
      break;
    }
    case TransferFunction::Kind::pq:
    case TransferFunction::Kind::hlg:
      break;  // said by cICP alone
  }
}

void PngWriter::run_protected(void (*body)(PngWriter&)) {
  if (call_under_setjmp(structs_.png, body, *this)) return;
  // libpng's state is undefined after png_error; nothing more may be written.
  failed_ = true;
  if (callback_exception_) std::rethrow_exception(std::exchange(callback_exception_, nullptr));
  throw IoError(output_.name(), "PNG encoder: " + error_message_);
}

void PngWriter::require_usable(const char* operation) const {
  if (failed_) throw std::logic_error(std::string("PNG writer: ") + operation + " after a failed write");
  if (finished_) throw std::logic_error(std::string("PNG writer: ") + operation + " after finish()");
}

template <typename Write>
void PngWriter::guarded(const char* operation, Write&& write) {
  require_usable(operation);
  try {
    write();
  } catch (...) {
    failed_ = true;
    throw;
  }
}

void PngWriter::write_row(std::span<const std::byte> row) { write_rows(row, 1); }

void PngWriter::write_rows(std::span<const std::byte> rows, std::size_t count) {
  require_usable("write_rows");
  // A caller's mistake leaves the file as it was; only a failed write ends it.
  if (rows_written_ + static_cast<std::int64_t>(count) > settings_.height)
    throw std::logic_error("PNG writer: more rows than the picture's height");
  if (rows.size() != count * row_bytes_) throw std::invalid_argument("PNG writer: a row must hold width * 3 samples");
  guarded("write_rows", [&] {
    image_data_->add_rows(rows, count);
    rows_written_ += static_cast<std::int64_t>(count);
  });
}

void PngWriter::finish() {
  require_usable("finish");
  if (rows_written_ != settings_.height)
    throw std::logic_error("PNG writer: finish() after " + std::to_string(rows_written_) + " of " +
                           std::to_string(settings_.height) + " rows");
  guarded("finish", [&] {
    image_data_->finish();
    static constexpr unsigned char end_chunk[12] = {0, 0, 0, 0, 'I', 'E', 'N', 'D', 0xAE, 0x42, 0x60, 0x82};
    output_.write(end_chunk, sizeof end_chunk);
  });
  finished_ = true;
}

void PngWriter::on_write(png_structp png, png_bytep data, png_size_t length) {
  auto* self = static_cast<PngWriter*>(png_get_io_ptr(png));
  bool failed = false;
  try {
    self->output_.write(data, length);
  } catch (...) {
    self->callback_exception_ = std::current_exception();
    failed = true;
  }
  // Outside the handler: a longjmp out of a catch block would leave the
  // exception's handling unfinished.
  if (failed) png_error(png, "write failed");
}

void PngWriter::on_error(png_structp png, png_const_charp message) {
  auto* self = static_cast<PngWriter*>(png_get_error_ptr(png));
  // Assigning may throw bad_alloc; that must not escape into libpng either.
  try {
    self->error_message_ = message != nullptr ? message : "unknown error";
  } catch (...) {
    self->callback_exception_ = std::current_exception();
  }
  png_longjmp(png, 1);
}

}  // namespace

std::unique_ptr<ImageWriter> make_writer(ByteSink& output, const WriterSettings& settings) {
  return std::make_unique<PngWriter>(output, settings);
}

}  // namespace wardtone::png
