// SPDX-License-Identifier: MIT
// jpeglib.h uses FILE and size_t without including their headers, so they
// come first; clang-format would sort them after it.
// clang-format off
#include <cstddef>
#include <cstdio>
#include <jpeglib.h>
// clang-format on

#include <algorithm>
#include <csetjmp>
#include <exception>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "wardtone/core/errors.hpp"
#include "wardtone/formats/jpeg.hpp"

namespace wardtone::jpeg {
namespace {

constexpr std::int64_t max_dimension = JPEG_MAX_DIMENSION;

// From quality 90 up, chroma keeps full resolution (see jpeg.hpp).
constexpr int full_chroma_quality = 90;

// A marker's length field counts itself: 65535 - 2 bytes of payload.
constexpr std::size_t max_marker_payload = 65533;

// libjpeg hands over full buffers of this size; an OutputFile buffers
// again, so this only sets how often the callback runs.
constexpr std::size_t destination_bytes = std::size_t{64} << 10;

// libjpeg's error manager, extended with where to jump and what it said.
// The message is a fixed array: nothing the longjmp skips may own memory.
struct ErrorManager {
  jpeg_error_mgr base{};
  std::jmp_buf jump{};
  char message[JMSG_LENGTH_MAX] = {};
};

class JpegWriter final : public ImageWriter {
 public:
  JpegWriter(ByteSink& output, const WriterSettings& settings);
  JpegWriter(const JpegWriter&) = delete;
  JpegWriter& operator=(const JpegWriter&) = delete;
  ~JpegWriter() override { jpeg_destroy_compress(&compress_); }  // safe on a never-created struct

  SampleType sample_type() const override { return SampleType::uint8; }
  void write_row(std::span<const std::byte> row) override;
  void finish() override;

 private:
  // libjpeg's calls that may end in error_exit, each run under setjmp. The
  // bodies hold only trivially destructible locals, because longjmp skips
  // destructors: no C++ object may live across a libjpeg call.
  static void start_body(JpegWriter& self);
  static void write_row_body(JpegWriter& self);
  static void finish_body(JpegWriter& self);
  void run_protected(void (*body)(JpegWriter&));
  friend bool call_under_setjmp(JpegWriter& self, void (*body)(JpegWriter&));

  static JpegWriter& owner(j_compress_ptr compress) { return *static_cast<JpegWriter*>(compress->client_data); }
  static void on_init_destination(j_compress_ptr compress);
  static boolean on_empty_output_buffer(j_compress_ptr compress);
  static void on_term_destination(j_compress_ptr compress);
  // Writes `count` bytes of the destination buffer; on failure keeps the
  // exception and jumps out of libjpeg.
  void write_or_jump(std::size_t count);
  [[noreturn]] static void on_error_exit(j_common_ptr common);
  static void on_emit_message(j_common_ptr, int) {}  // warnings and traces stay off stderr
  static void on_output_message(j_common_ptr) {}

  void require_usable(const char* operation) const;

  ByteSink& output_;
  WriterSettings settings_;
  ErrorManager errors_;
  jpeg_destination_mgr destination_{};
  jpeg_compress_struct compress_{};
  std::vector<JOCTET> buffer_;

  JSAMPROW pending_row_ = nullptr;
  std::size_t row_bytes_ = 0;
  std::int64_t rows_written_ = 0;
  bool finished_ = false;
  bool failed_ = false;

  // What stopped libjpeg when it was not libjpeg itself: the sink's exception.
  std::exception_ptr callback_exception_;
};

// The only frame that calls setjmp. Nothing here has a destructor, so the
// longjmp from on_error_exit() back into it skips no C++ cleanup.
bool call_under_setjmp(JpegWriter& self, void (*body)(JpegWriter&)) {
  if (setjmp(self.errors_.jump)) return false;
  body(self);
  return true;
}

JpegWriter::JpegWriter(ByteSink& output, const WriterSettings& settings) : output_(output), settings_(settings) {
  if (settings_.width <= 0 || settings_.height <= 0)
    throw std::invalid_argument("JPEG writer needs a positive width and height");
  if (settings_.quality < 1 || settings_.quality > 100)
    throw std::invalid_argument("JPEG quality must be 1 to 100, not " + std::to_string(settings_.quality));
  if (settings_.width > max_dimension || settings_.height > max_dimension)
    throw LimitExceeded(output_.name(),
                        "a JPEG picture is at most " + std::to_string(max_dimension) + " pixels wide and high");

  row_bytes_ = static_cast<std::size_t>(settings_.width) * 3;
  buffer_.resize(destination_bytes);

  compress_.err = jpeg_std_error(&errors_.base);
  errors_.base.error_exit = on_error_exit;
  errors_.base.emit_message = on_emit_message;
  errors_.base.output_message = on_output_message;
  compress_.client_data = this;
  destination_.init_destination = on_init_destination;
  destination_.empty_output_buffer = on_empty_output_buffer;
  destination_.term_destination = on_term_destination;
  run_protected(start_body);
}

void JpegWriter::start_body(JpegWriter& self) {
  j_compress_ptr compress = &self.compress_;
  const WriterSettings& settings = self.settings_;

  // jpeg_create_compress keeps err and client_data and clears the rest.
  jpeg_create_compress(compress);
  compress->dest = &self.destination_;
  compress->image_width = static_cast<JDIMENSION>(settings.width);
  compress->image_height = static_cast<JDIMENSION>(settings.height);
  compress->input_components = 3;
  compress->in_color_space = JCS_RGB;
  jpeg_set_defaults(compress);
  jpeg_set_quality(compress, settings.quality, TRUE);
  // Optimised Huffman tables make libjpeg buffer every coefficient of the
  // picture for a statistics pass: the whole picture in memory.
  compress->optimize_coding = FALSE;
  if (settings.quality >= full_chroma_quality) {
    // jpeg_set_defaults samples luma 2x2 against chroma 1x1, i.e. 4:2:0;
    // equal factors give 4:4:4.
    compress->comp_info[0].h_samp_factor = 1;
    compress->comp_info[0].v_samp_factor = 1;
  }
  jpeg_start_compress(compress, TRUE);

  // Markers written now follow libjpeg's SOI and JFIF APP0.
  if (!settings.icc_profile.empty())
    jpeg_write_icc_profile(compress, settings.icc_profile.data(), static_cast<unsigned int>(settings.icc_profile.size()));
  const std::string& comment = settings.comment;
  for (std::size_t at = 0; at < comment.size(); at += max_marker_payload) {
    const std::size_t length = std::min(max_marker_payload, comment.size() - at);
    jpeg_write_marker(compress, JPEG_COM, reinterpret_cast<const JOCTET*>(comment.data() + at),
                      static_cast<unsigned int>(length));
  }
}

void JpegWriter::write_row_body(JpegWriter& self) {
  JSAMPROW rows[1] = {self.pending_row_};
  if (jpeg_write_scanlines(&self.compress_, rows, 1) != 1) {
    // Only a suspending destination can refuse a line, and this one never suspends.
    std::snprintf(self.errors_.message, sizeof self.errors_.message, "libjpeg did not accept a scanline");
    std::longjmp(self.errors_.jump, 1);
  }
}

void JpegWriter::finish_body(JpegWriter& self) { jpeg_finish_compress(&self.compress_); }

void JpegWriter::run_protected(void (*body)(JpegWriter&)) {
  if (call_under_setjmp(*this, body)) return;
  // libjpeg's state is undefined after error_exit; only jpeg_destroy may follow.
  failed_ = true;
  if (callback_exception_) std::rethrow_exception(std::exchange(callback_exception_, nullptr));
  throw IoError(output_.name(), std::string("JPEG encoder: ") + errors_.message);
}

void JpegWriter::require_usable(const char* operation) const {
  if (failed_) throw std::logic_error(std::string("JPEG writer: ") + operation + " after a failed write");
  if (finished_) throw std::logic_error(std::string("JPEG writer: ") + operation + " after finish()");
}

void JpegWriter::write_row(std::span<const std::byte> row) {
  require_usable("write_row");
  if (rows_written_ >= settings_.height) throw std::logic_error("JPEG writer: more rows than the picture's height");
  if (row.size() != row_bytes_) throw std::invalid_argument("JPEG writer: a row must hold width * 3 samples");
  // libjpeg's API predates const; it only reads the samples.
  pending_row_ = reinterpret_cast<JSAMPROW>(const_cast<std::byte*>(row.data()));
  run_protected(write_row_body);
  ++rows_written_;
}

void JpegWriter::finish() {
  require_usable("finish");
  if (rows_written_ != settings_.height)
    throw std::logic_error("JPEG writer: finish() after " + std::to_string(rows_written_) + " of " +
                           std::to_string(settings_.height) + " rows");
  run_protected(finish_body);
  finished_ = true;
}

void JpegWriter::on_init_destination(j_compress_ptr compress) {
  JpegWriter& self = owner(compress);
  self.destination_.next_output_byte = self.buffer_.data();
  self.destination_.free_in_buffer = self.buffer_.size();
}

boolean JpegWriter::on_empty_output_buffer(j_compress_ptr compress) {
  JpegWriter& self = owner(compress);
  // libjpeg's contract: the whole buffer is due, whatever free_in_buffer says.
  self.write_or_jump(self.buffer_.size());
  self.destination_.next_output_byte = self.buffer_.data();
  self.destination_.free_in_buffer = self.buffer_.size();
  return TRUE;
}

void JpegWriter::on_term_destination(j_compress_ptr compress) {
  JpegWriter& self = owner(compress);
  self.write_or_jump(self.buffer_.size() - self.destination_.free_in_buffer);
}

void JpegWriter::write_or_jump(std::size_t count) {
  bool failed = false;
  try {
    output_.write(buffer_.data(), count);
  } catch (...) {
    callback_exception_ = std::current_exception();
    failed = true;
  }
  // Outside the handler: a longjmp out of a catch block would leave the
  // exception's handling unfinished.
  if (failed) std::longjmp(errors_.jump, 1);
}

void JpegWriter::on_error_exit(j_common_ptr common) {
  ErrorManager& errors = static_cast<JpegWriter*>(common->client_data)->errors_;
  (*common->err->format_message)(common, errors.message);
  std::longjmp(errors.jump, 1);
}

}  // namespace

std::unique_ptr<ImageWriter> make_writer(ByteSink& output, const WriterSettings& settings) {
  return std::make_unique<JpegWriter>(output, settings);
}

}  // namespace wardtone::jpeg
