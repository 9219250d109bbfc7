// SPDX-License-Identifier: MIT
#include <cstring>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "wardtone/core/errors.hpp"
#include "wardtone/formats/ppm.hpp"

namespace wardtone::ppm {
namespace {

// Netpbm itself has no limit; this one keeps every row size well inside
// size_t arithmetic.
constexpr std::int64_t max_dimension = std::int64_t{1} << 31;

// One "# " line per line of the comment. Netpbm ends a comment at CR or LF,
// so either inside the text would start pixel-header parsing mid-comment.
std::string comment_lines(const std::string& comment) {
  std::string lines;
  if (comment.empty()) return lines;
  std::size_t start = 0;
  for (;;) {
    const std::size_t end = comment.find_first_of("\r\n", start);
    const std::string_view line = std::string_view(comment).substr(start, end == std::string::npos ? end : end - start);
    lines += line.empty() ? "#" : "# ";
    lines += line;
    lines += '\n';
    if (end == std::string::npos) break;
    start = end + 1;
    if (comment[end] == '\r' && start < comment.size() && comment[start] == '\n') ++start;
    if (start == comment.size()) break;  // a final line end adds no empty comment
  }
  return lines;
}

class PpmWriter final : public ImageWriter {
 public:
  PpmWriter(ByteSink& output, const WriterSettings& settings) : output_(output), settings_(settings) {
    if (settings_.width <= 0 || settings_.height <= 0)
      throw std::invalid_argument("PPM writer needs a positive width and height");
    if (settings_.width > max_dimension || settings_.height > max_dimension)
      throw LimitExceeded(output_.name(), "a PPM picture written here is at most 2^31 pixels wide and high");
    if (settings_.bits != 8 && settings_.bits != 16)
      throw Unsupported(output_.name(), "PPM output is 8 or 16 bits per channel");

    const auto width = static_cast<std::size_t>(settings_.width);
    const std::size_t sample_bytes = settings_.bits == 16 ? 2 : 1;
    input_row_bytes_ = width * 3 * sample_bytes;
    file_row_.resize(width * (settings_.grey ? 1 : 3) * sample_bytes);

    const std::string header = std::string(settings_.grey ? "P5" : "P6") + "\n" + comment_lines(settings_.comment) +
                               std::to_string(settings_.width) + " " + std::to_string(settings_.height) + "\n" +
                               (settings_.bits == 16 ? "65535" : "255") + "\n";
    output_.write(header.data(), header.size());
  }

  SampleType sample_type() const override { return settings_.bits == 16 ? SampleType::uint16 : SampleType::uint8; }

  void write_row(std::span<const std::byte> row) override {
    if (finished_) throw std::logic_error("PPM writer: write_row after finish()");
    if (rows_written_ >= settings_.height) throw std::logic_error("PPM writer: more rows than the picture's height");
    if (row.size() != input_row_bytes_) throw std::invalid_argument("PPM writer: a row must hold width * 3 samples");

    const auto width = static_cast<std::size_t>(settings_.width);
    const std::size_t stride = settings_.grey ? 3 : 1;  // input samples per written sample
    const std::size_t written_samples = settings_.grey ? width : width * 3;
    if (settings_.bits == 8) {
      for (std::size_t i = 0; i < written_samples; ++i) file_row_[i] = static_cast<std::uint8_t>(row[i * stride]);
    } else {
      for (std::size_t i = 0; i < written_samples; ++i) {
        // The caller's row need not be aligned for uint16_t.
        std::uint16_t sample = 0;
        std::memcpy(&sample, row.data() + 2 * i * stride, sizeof sample);
        file_row_[2 * i] = static_cast<std::uint8_t>(sample >> 8);
        file_row_[2 * i + 1] = static_cast<std::uint8_t>(sample & 0xff);
      }
    }
    output_.write(file_row_.data(), file_row_.size());
    ++rows_written_;
  }

  void finish() override {
    if (finished_) throw std::logic_error("PPM writer: finish() called twice");
    if (rows_written_ != settings_.height)
      throw std::logic_error("PPM writer: finish() after " + std::to_string(rows_written_) + " of " +
                             std::to_string(settings_.height) + " rows");
    finished_ = true;
  }

 private:
  ByteSink& output_;
  WriterSettings settings_;
  std::size_t input_row_bytes_ = 0;
  std::vector<std::uint8_t> file_row_;
  std::int64_t rows_written_ = 0;
  bool finished_ = false;
};

}  // namespace

std::unique_ptr<ImageWriter> make_writer(ByteSink& output, const WriterSettings& settings) {
  return std::make_unique<PpmWriter>(output, settings);
}

}  // namespace wardtone::ppm
