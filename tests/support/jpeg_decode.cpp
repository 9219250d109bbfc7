// SPDX-License-Identifier: MIT
#include "jpeg_decode.hpp"

// jpeglib.h uses FILE and size_t without including their headers, so they
// come first; clang-format would sort them after it.
// clang-format off
#include <cstddef>
#include <cstdio>
#include <jpeglib.h>
// clang-format on

#include <csetjmp>
#include <fstream>
#include <iterator>
#include <stdexcept>

namespace wardtone::test {
namespace {

// State shared with libjpeg's callbacks. Everything the longjmp may skip
// over is trivially destructible; the message is a fixed buffer for that
// reason.
struct ReadState {
  jpeg_error_mgr errors{};
  std::jmp_buf jump{};
  char message[JMSG_LENGTH_MAX] = {};
  bool warned = false;
  jpeg_decompress_struct decompress{};
  std::uint8_t* pixels = nullptr;
  std::size_t row_bytes = 0;
};

ReadState& state_of(j_common_ptr common) { return *static_cast<ReadState*>(common->client_data); }

[[noreturn]] void on_error_exit(j_common_ptr common) {
  ReadState& state = state_of(common);
  (*common->err->format_message)(common, state.message);
  std::longjmp(state.jump, 1);
}

// libjpeg warns about corrupt data and carries on; a test wants to know, so
// the first warning is kept and fails the decode once libjpeg returns.
void on_emit_message(j_common_ptr common, int level) {
  ReadState& state = state_of(common);
  if (level >= 0 || state.warned) return;
  (*common->err->format_message)(common, state.message);
  state.warned = true;
}

void on_output_message(j_common_ptr) {}

// Each stage runs under its own setjmp in a frame without C++ objects.
bool read_header(ReadState& state, const std::uint8_t* data, std::size_t size) {
  if (setjmp(state.jump)) return false;
  jpeg_create_decompress(&state.decompress);
  jpeg_mem_src(&state.decompress, data, static_cast<unsigned long>(size));
  jpeg_save_markers(&state.decompress, JPEG_COM, 0xffff);
  jpeg_read_header(&state.decompress, TRUE);
  state.decompress.out_color_space = JCS_RGB;
  jpeg_start_decompress(&state.decompress);
  return true;
}

bool read_pixels_and_end(ReadState& state) {
  if (setjmp(state.jump)) return false;
  while (state.decompress.output_scanline < state.decompress.output_height) {
    JSAMPROW row = state.pixels + state.decompress.output_scanline * state.row_bytes;
    jpeg_read_scanlines(&state.decompress, &row, 1);
  }
  jpeg_finish_decompress(&state.decompress);
  return true;
}

// Releases libjpeg's memory whichever way decode_jpeg leaves.
struct DestroyOnExit {
  explicit DestroyOnExit(ReadState& s) : state(s) {}
  DestroyOnExit(const DestroyOnExit&) = delete;
  DestroyOnExit& operator=(const DestroyOnExit&) = delete;
  ~DestroyOnExit() { jpeg_destroy_decompress(&state.decompress); }
  ReadState& state;
};

[[noreturn]] void fail(const std::string& why) { throw std::runtime_error("decode_jpeg: " + why); }

}  // namespace

std::string DecodedJpeg::comment() const {
  std::string joined;
  for (const std::string& c : comments) joined += c;
  return joined;
}

DecodedJpeg decode_jpeg(std::span<const std::uint8_t> bytes) {
  if (bytes.size() < 2 || bytes[0] != 0xff || bytes[1] != 0xd8) fail("no SOI marker");

  ReadState state;
  state.decompress.err = jpeg_std_error(&state.errors);
  state.errors.error_exit = on_error_exit;
  state.errors.emit_message = on_emit_message;
  state.errors.output_message = on_output_message;
  state.decompress.client_data = &state;
  DestroyOnExit destroy(state);

  if (!read_header(state, bytes.data(), bytes.size())) fail(state.message);
  if (state.warned) fail(state.message);

  const jpeg_decompress_struct& d = state.decompress;
  DecodedJpeg jpeg;
  jpeg.width = static_cast<int>(d.output_width);
  jpeg.height = static_cast<int>(d.output_height);
  jpeg.components = d.num_components;
  jpeg.jpeg_color_space = static_cast<int>(d.jpeg_color_space);
  jpeg.jfif = d.saw_JFIF_marker != 0;
  jpeg.progressive = d.progressive_mode != 0;
  for (int c = 0; c < d.num_components; ++c) {
    jpeg.h_sampling.push_back(d.comp_info[c].h_samp_factor);
    jpeg.v_sampling.push_back(d.comp_info[c].v_samp_factor);
  }
  for (jpeg_saved_marker_ptr marker = d.marker_list; marker != nullptr; marker = marker->next)
    if (marker->marker == JPEG_COM)
      jpeg.comments.emplace_back(reinterpret_cast<const char*>(marker->data), marker->data_length);
  if (d.output_components != 3) fail("libjpeg did not deliver RGB");

  state.row_bytes = static_cast<std::size_t>(jpeg.width) * 3;
  jpeg.samples.resize(state.row_bytes * static_cast<std::size_t>(jpeg.height));
  state.pixels = jpeg.samples.data();
  if (!read_pixels_and_end(state)) fail(state.message);
  if (state.warned) fail(state.message);
  return jpeg;
}

DecodedJpeg decode_jpeg(const std::filesystem::path& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) fail("cannot open " + path.string());
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  if (file.bad()) fail("cannot read " + path.string());
  return decode_jpeg(bytes);
}

}  // namespace wardtone::test
