// SPDX-License-Identifier: MIT
#include "png_decode.hpp"

#include <png.h>

#include <algorithm>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>

namespace wardtone::test {
namespace {

constexpr std::uint8_t png_signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};

std::uint32_t big_endian_32(const std::uint8_t* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) | std::uint32_t{p[3]};
}

// State shared with libpng's callbacks. Everything the longjmp may skip over
// is trivially destructible; the message is a fixed buffer for that reason.
struct ReadState {
  const std::uint8_t* data = nullptr;
  std::size_t size = 0;
  std::size_t position = 0;
  char message[256] = {};
  png_structp png = nullptr;
  png_infop info = nullptr;
  png_bytepp rows = nullptr;
};

void on_read(png_structp png, png_bytep out, png_size_t length) {
  auto* state = static_cast<ReadState*>(png_get_io_ptr(png));
  if (state->size - state->position < length) png_error(png, "unexpected end of file");
  std::memcpy(out, state->data + state->position, length);
  state->position += length;
}

[[noreturn]] void on_error(png_structp png, png_const_charp message) {
  auto* state = static_cast<ReadState*>(png_get_error_ptr(png));
  std::snprintf(state->message, sizeof state->message, "%s", message != nullptr ? message : "unknown error");
  png_longjmp(png, 1);
}

void on_warning(png_structp, png_const_charp) {}

// Each stage runs under its own setjmp in a frame without C++ objects.
bool read_header(ReadState& state) {
  if (setjmp(png_jmpbuf(state.png))) return false;
  png_set_user_limits(state.png, 0x7fffffff, 0x7fffffff);
  png_read_info(state.png, state.info);
  // One sample per byte (or two) whatever the depth; no other transform, so
  // the samples are the stored ones.
  if (png_get_bit_depth(state.png, state.info) < 8) png_set_packing(state.png);
  png_set_interlace_handling(state.png);
  png_read_update_info(state.png, state.info);
  return true;
}

bool read_pixels_and_end(ReadState& state) {
  if (setjmp(png_jmpbuf(state.png))) return false;
  png_read_image(state.png, state.rows);
  png_read_end(state.png, state.info);
  return true;
}

bool read_one_row(ReadState& state, png_bytep row) {
  if (setjmp(png_jmpbuf(state.png))) return false;
  png_read_row(state.png, row, nullptr);
  return true;
}

bool read_end(ReadState& state) {
  if (setjmp(png_jmpbuf(state.png))) return false;
  png_read_end(state.png, nullptr);
  return true;
}

void on_file_read(png_structp png, png_bytep out, png_size_t length) {
  auto* file = static_cast<std::FILE*>(png_get_io_ptr(png));
  if (std::fread(out, 1, length, file) != length) png_error(png, "unexpected end of file");
}

struct ReadStructs {
  ReadStructs() = default;
  ReadStructs(const ReadStructs&) = delete;
  ReadStructs& operator=(const ReadStructs&) = delete;
  ~ReadStructs() { png_destroy_read_struct(&png, &info, nullptr); }
  png_structp png = nullptr;
  png_infop info = nullptr;
};

[[noreturn]] void fail(const std::string& why) { throw std::runtime_error("decode_png: " + why); }

// The raw chunk walk: presence and stored values of the colour and text
// chunks, independent of libpng's interpretation.
void walk_chunks(std::span<const std::uint8_t> bytes, DecodedPng& png) {
  std::size_t at = sizeof png_signature;
  while (at + 12 <= bytes.size()) {
    std::uint32_t length = big_endian_32(bytes.data() + at);
    std::string name(reinterpret_cast<const char*>(bytes.data() + at + 4), 4);
    if (length > bytes.size() - at - 12) fail("chunk " + name + " runs past the end of the file");
    const std::uint8_t* data = bytes.data() + at + 8;
    png.chunk_names.push_back(name);
    auto need = [&](std::uint32_t expected) {
      if (length != expected) fail("chunk " + name + " has length " + std::to_string(length));
    };
    if (name == "sRGB") {
      need(1);
      png.srgb_intent = data[0];
    } else if (name == "gAMA") {
      need(4);
      png.gamma = big_endian_32(data);
    } else if (name == "cHRM") {
      need(32);
      PngChromaticities c;
      std::int64_t* fields[8] = {&c.white_x, &c.white_y, &c.red_x,  &c.red_y,
                                 &c.green_x, &c.green_y, &c.blue_x, &c.blue_y};
      for (int i = 0; i < 8; ++i) *fields[i] = big_endian_32(data + 4 * i);
      png.chromaticities = c;
    }
    at += 12 + std::size_t{length};
    if (name == "IEND") break;
  }
}

}  // namespace

bool DecodedPng::has_chunk(const std::string& name) const {
  return std::find(chunk_names.begin(), chunk_names.end(), name) != chunk_names.end();
}

std::optional<std::string> DecodedPng::text_value(const std::string& key) const {
  for (const PngText& t : text)
    if (t.key == key) return t.value;
  return std::nullopt;
}

DecodedPng decode_png(std::span<const std::uint8_t> bytes) {
  if (bytes.size() < sizeof png_signature ||
      !std::equal(std::begin(png_signature), std::end(png_signature), bytes.begin()))
    fail("not a PNG signature");

  ReadState state;
  state.data = bytes.data();
  state.size = bytes.size();
  ReadStructs structs;
  structs.png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &state, on_error, on_warning);
  if (structs.png == nullptr) fail("png_create_read_struct failed");
  structs.info = png_create_info_struct(structs.png);
  if (structs.info == nullptr) fail("png_create_info_struct failed");
  state.png = structs.png;
  state.info = structs.info;
  png_set_read_fn(structs.png, &state, on_read);
  // Ancillary chunks must not be skipped quietly on CRC errors: a test wants to know.
  png_set_crc_action(structs.png, PNG_CRC_ERROR_QUIT, PNG_CRC_ERROR_QUIT);

  if (!read_header(state)) fail(state.message);

  DecodedPng png;
  png.width = png_get_image_width(structs.png, structs.info);
  png.height = png_get_image_height(structs.png, structs.info);
  png.bit_depth = png_get_bit_depth(structs.png, structs.info);
  png.color_type = png_get_color_type(structs.png, structs.info);
  png.channels = png_get_channels(structs.png, structs.info);
  png.interlace = png_get_interlace_type(structs.png, structs.info);

  std::size_t row_bytes = png_get_rowbytes(structs.png, structs.info);
  std::vector<std::uint8_t> pixels(row_bytes * png.height);
  std::vector<png_bytep> rows(png.height);
  for (std::uint32_t y = 0; y < png.height; ++y) rows[y] = pixels.data() + y * row_bytes;
  state.rows = rows.data();
  if (!read_pixels_and_end(state)) fail(state.message);

  std::size_t count = static_cast<std::size_t>(png.width) * png.height * static_cast<std::size_t>(png.channels);
  png.samples.resize(count);
  // The depth after png_set_packing: 16 stays 16 (big-endian), the rest are bytes.
  if (png.bit_depth == 16) {
    for (std::uint32_t y = 0; y < png.height; ++y)
      for (std::size_t i = 0; i < std::size_t{png.width} * static_cast<std::size_t>(png.channels); ++i) {
        const std::uint8_t* p = rows[y] + 2 * i;
        png.samples[y * std::size_t{png.width} * static_cast<std::size_t>(png.channels) + i] =
            static_cast<std::uint16_t>((p[0] << 8) | p[1]);
      }
  } else {
    for (std::uint32_t y = 0; y < png.height; ++y)
      for (std::size_t i = 0; i < std::size_t{png.width} * static_cast<std::size_t>(png.channels); ++i)
        png.samples[y * std::size_t{png.width} * static_cast<std::size_t>(png.channels) + i] = rows[y][i];
  }

  png_textp text = nullptr;
  int text_count = png_get_text(structs.png, structs.info, &text, nullptr);
  for (int i = 0; i < text_count; ++i) {
    PngText t;
    int compression = text[i].compression;
    t.chunk = compression == PNG_TEXT_COMPRESSION_NONE   ? "tEXt"
              : compression == PNG_TEXT_COMPRESSION_zTXt ? "zTXt"
                                                         : "iTXt";
    t.key = text[i].key;
    std::size_t length = compression >= PNG_ITXT_COMPRESSION_NONE ? text[i].itxt_length : text[i].text_length;
    t.value.assign(text[i].text, length);
    png.text.push_back(std::move(t));
  }

  walk_chunks(bytes, png);
  return png;
}

DecodedPng decode_png(const std::filesystem::path& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) fail("cannot open " + path.string());
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  if (file.bad()) fail("cannot read " + path.string());
  return decode_png(bytes);
}

struct PngRowReader::State {
  ReadState read;
  ReadStructs structs;
  std::FILE* file = nullptr;
  std::uint32_t rows_left = 0;
  ~State() {
    if (file != nullptr) std::fclose(file);
  }
};

PngRowReader::PngRowReader(const std::filesystem::path& path) : state_(std::make_unique<State>()) {
  State& s = *state_;
  s.file = std::fopen(path.c_str(), "rb");
  if (s.file == nullptr) fail("cannot open " + path.string());
  std::uint8_t signature[sizeof png_signature] = {};
  if (std::fread(signature, 1, sizeof signature, s.file) != sizeof signature ||
      !std::equal(std::begin(png_signature), std::end(png_signature), std::begin(signature)))
    fail("not a PNG signature");
  s.structs.png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &s.read, on_error, on_warning);
  if (s.structs.png == nullptr) fail("png_create_read_struct failed");
  s.structs.info = png_create_info_struct(s.structs.png);
  if (s.structs.info == nullptr) fail("png_create_info_struct failed");
  s.read.png = s.structs.png;
  s.read.info = s.structs.info;
  png_set_read_fn(s.structs.png, s.file, on_file_read);
  png_set_sig_bytes(s.structs.png, sizeof png_signature);
  png_set_crc_action(s.structs.png, PNG_CRC_ERROR_QUIT, PNG_CRC_ERROR_QUIT);
  if (!read_header(s.read)) fail(s.read.message);
  if (png_get_interlace_type(s.structs.png, s.structs.info) != PNG_INTERLACE_NONE)
    fail("PngRowReader reads non-interlaced files only");
  width_ = png_get_image_width(s.structs.png, s.structs.info);
  height_ = png_get_image_height(s.structs.png, s.structs.info);
  bit_depth_ = png_get_bit_depth(s.structs.png, s.structs.info);
  color_type_ = png_get_color_type(s.structs.png, s.structs.info);
  channels_ = png_get_channels(s.structs.png, s.structs.info);
  row_bytes_ = png_get_rowbytes(s.structs.png, s.structs.info);
  s.rows_left = height_;
}

PngRowReader::~PngRowReader() = default;

void PngRowReader::read_row(std::span<std::uint8_t> row) {
  if (row.size() != row_bytes_) throw std::invalid_argument("PngRowReader::read_row: the row must be row_bytes() long");
  if (state_->rows_left == 0) fail("read past the last row");
  if (!read_one_row(state_->read, row.data())) fail(state_->read.message);
  --state_->rows_left;
}

void PngRowReader::finish() {
  if (state_->rows_left != 0) fail(std::to_string(state_->rows_left) + " rows left unread");
  if (!read_end(state_->read)) fail(state_->read.message);
}

std::string picture_difference(const DecodedPng& a, const DecodedPng& b) {
  if (a.width != b.width || a.height != b.height) return "size";
  if (a.bit_depth != b.bit_depth || a.color_type != b.color_type || a.channels != b.channels) return "sample format";
  if (a.samples != b.samples) return "pixels";
  if (a.chunk_names != b.chunk_names) return "chunks";
  if (a.srgb_intent != b.srgb_intent || a.gamma != b.gamma) return "colour chunks";
  if (a.chromaticities != b.chromaticities) return "cHRM";
  if (a.text.size() != b.text.size()) return "text chunks";
  for (std::size_t i = 0; i < a.text.size(); ++i)
    if (a.text[i].chunk != b.text[i].chunk || a.text[i].key != b.text[i].key || a.text[i].value != b.text[i].value)
      return "text " + a.text[i].key;
  return "";
}

}  // namespace wardtone::test
