// SPDX-License-Identifier: MIT
#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include "formats/pfm/pfm_detail.hpp"
#include "formats/row_band.hpp"
#include "wardtone/core/color.hpp"
#include "wardtone/core/errors.hpp"
#include "wardtone/formats/pfm.hpp"

namespace wardtone::pfm {
namespace {

constexpr std::int64_t max_dimension = std::int64_t{1} << 31;
constexpr std::int64_t max_pixels = std::int64_t{1} << 40;
constexpr std::uint64_t sample_bytes = 4;

// Longer than any number a writer prints ("-1.000000" or a 17-digit double),
// short enough that binary data fed by mistake is refused at once.
constexpr std::size_t max_field_bytes = 64;

// The C locale's isspace, without the locale: the header is ASCII whatever
// the user's environment says.
bool is_whitespace(int byte) {
  return byte == ' ' || byte == '\t' || byte == '\n' || byte == '\v' || byte == '\f' || byte == '\r';
}

struct Header {
  std::int64_t width = 0;
  std::int64_t height = 0;
  int channels = 3;
  bool little_endian = true;
  std::uint64_t data_offset = 0;
  ImageInfo info;
};

class HeaderParser {
 public:
  explicit HeaderParser(InputFile& input) : input_(input) {}

  Header parse() {
    read_magic();
    header_.width = parse_dimension(read_field("width"), "width");
    header_.height = parse_dimension(read_field("height"), "height");
    const std::string scale_text = read_field("scale");
    // read_field stopped on the single whitespace byte that ends the header.
    header_.data_offset = input_.position();
    const double scale = parse_scale(scale_text);
    header_.little_endian = std::signbit(scale);
    fill_info(scale, scale_text);
    check_size();
    return std::move(header_);
  }

 private:
  [[noreturn]] void fail(const std::string& message) const { throw CorruptInput(input_.name(), message); }

  void read_magic() {
    const int p = input_.get();
    const int kind = input_.get();
    const int separator = input_.get();
    if (p != 'P' || (kind != 'F' && kind != 'f') || !is_whitespace(separator))
      fail("not a PFM file: it does not start with \"PF\" or \"Pf\" and a whitespace");
    header_.channels = kind == 'F' ? 3 : 1;
  }

  // The next field: any run of whitespace, then bytes up to (and consuming)
  // the next whitespace byte. The byte after the scale must be the last
  // header byte, which is why the terminator is consumed here and no more.
  std::string read_field(const char* what) {
    int byte = input_.get();
    while (is_whitespace(byte)) byte = input_.get();
    if (byte < 0) fail(std::string("truncated header: the file ends before the ") + what);
    if (byte == '#') fail(std::string("a '#' where the ") + what + " should be: PFM headers have no comments");
    std::string field;
    while (byte >= 0 && !is_whitespace(byte)) {
      if (field.size() == max_field_bytes) fail(std::string("the ") + what + " field is not a number");
      field.push_back(static_cast<char>(byte));
      byte = input_.get();
    }
    if (byte < 0) fail(std::string("truncated header: the file ends after the ") + what);
    terminator_ = byte;
    return field;
  }

  std::int64_t parse_dimension(const std::string& text, const char* what) const {
    // Digits only: from_chars alone would accept a leading '-'.
    const bool digits =
        !text.empty() && std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; });
    if (!digits) fail(std::string("the ") + what + " \"" + text + "\" is not a positive decimal integer");
    std::uint64_t value = 0;
    auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (error == std::errc::result_out_of_range || (error == std::errc() && value > std::uint64_t{max_dimension}))
      throw LimitExceeded(input_.name(), std::string("the ") + what + " " + text + " is more than 2^31 pixels");
    if (error != std::errc() || end != text.data() + text.size())
      fail(std::string("the ") + what + " \"" + text + "\" is not a positive decimal integer");
    if (value == 0) fail(std::string("the ") + what + " is 0");
    return static_cast<std::int64_t>(value);
  }

  double parse_scale(const std::string& text) const {
    std::string_view digits = text;
    // from_chars refuses a leading '+', which a writer may well print.
    if (digits.size() > 1 && digits.front() == '+' && digits[1] != '-') digits.remove_prefix(1);
    double value = 0.0;
    auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
    if (error != std::errc() || end != digits.data() + digits.size())
      fail("the scale \"" + text + "\" is not a decimal number");
    if (!std::isfinite(value)) fail("the scale \"" + text + "\" is not finite, so it gives no byte order");
    if (value == 0.0) fail("the scale is zero, so it gives no byte order");
    return value;
  }

  void fill_info(double scale, const std::string& scale_text) {
    ImageInfo& info = header_.info;
    info.width = header_.width;
    info.height = header_.height;
    info.format = "pfm";
    info.layout = {header_.channels == 3 ? "channels R G B, 32-bit float" : "channel Y (grey), 32-bit float"};
    info.primaries = srgb_primaries;
    info.to_absolute = {1.0, 1.0, 1.0};
    info.absolute = false;
    if (std::fabs(scale) != 1.0) {
      std::string magnitude = scale_text;
      if (!magnitude.empty() && (magnitude.front() == '-' || magnitude.front() == '+')) magnitude.erase(0, 1);
      info.warnings.push_back("PFM scale " + magnitude + " ignored; use --scale to calibrate");
    }
  }

  void check_size() {
    const std::int64_t width = header_.width, height = header_.height;
    const std::string size =
        std::to_string(width) + " x " + std::to_string(height) + (header_.channels == 3 ? " colour" : " grey");
    if (width * height > max_pixels)
      throw LimitExceeded(input_.name(), "a " + size + " picture: more than 2^40 pixels");
    const std::uint64_t expected = static_cast<std::uint64_t>(width) * static_cast<std::uint64_t>(height) *
                                   static_cast<std::uint64_t>(header_.channels) * sample_bytes;
    std::uint64_t available = input_.size() - header_.data_offset;
    // A text-mode writer on Windows ends the header with CR LF. Only the file
    // size can tell that from a first sample whose first byte is 0x0a, so
    // the second byte is taken only when it makes the size exact.
    if (terminator_ == '\r' && available == expected + 1 && input_.get() == '\n') {
      header_.data_offset += 1;
      available -= 1;
      header_.info.warnings.push_back("PFM header ends in CR LF; taken as one line end");
    }
    if (available < expected)
      fail("truncated: a " + size + " picture: expected " + std::to_string(expected) + " bytes of pixels, found " +
           std::to_string(available) + " after the " + std::to_string(header_.data_offset) + "-byte header");
    if (available > expected)
      header_.info.warnings.push_back(std::to_string(available - expected) + " bytes after the last PFM pixel ignored");
  }

  InputFile& input_;
  Header header_;
  int terminator_ = -1;
};

float load_float(const std::uint8_t* bytes, bool little_endian) {
  const std::uint32_t b0 = bytes[0], b1 = bytes[1], b2 = bytes[2], b3 = bytes[3];
  const std::uint32_t bits =
      little_endian ? b0 | (b1 << 8) | (b2 << 16) | (b3 << 24) : b3 | (b2 << 8) | (b1 << 16) | (b0 << 24);
  return std::bit_cast<float>(bits);
}

// The file stores the bottom row first, so display rows are read as bands of
// consecutive file rows, the band holding the top rows first: one seek and one
// read per band instead of one per row, in memory bounded by band_bytes. The
// band holds the file's bytes, by file row.
class PfmReader final : public ImageReader {
 public:
  PfmReader(InputFile input, Header header, std::size_t band_bytes)
      : input_(std::move(input)), header_(std::move(header)) {
    file_row_bytes_ =
        static_cast<std::size_t>(header_.width) * static_cast<std::size_t>(header_.channels) * sample_bytes;
    band_ = Band::for_bytes(band_bytes, header_.height, file_row_bytes_);
  }

  const ImageInfo& info() const override { return header_.info; }

  void read_row(std::span<float> row) override {
    if (row.size() != static_cast<std::size_t>(header_.width) * 3)
      throw std::invalid_argument("read_row: the row needs width * 3 floats");
    if (next_row_ >= header_.height) throw std::logic_error("read_row: past the last row of " + input_.name());
    const std::int64_t file_row = header_.height - 1 - next_row_;
    if (!band_.holds(file_row)) fill_band(file_row);
    const std::uint8_t* samples = band_.row(file_row).data();
    const auto width = static_cast<std::size_t>(header_.width);
    const bool little_endian = header_.little_endian;
    if (header_.channels == 3) {
      for (std::size_t i = 0; i < width * 3; ++i) row[i] = load_float(samples + 4 * i, little_endian);
    } else {
      for (std::size_t x = 0; x < width; ++x) {
        const float grey = load_float(samples + 4 * x, little_endian);
        row[3 * x] = grey;
        row[3 * x + 1] = grey;
        row[3 * x + 2] = grey;
      }
    }
    ++next_row_;
  }

  // The band is kept: one holding the top row serves the second pass as it is.
  void restart() override { next_row_ = 0; }

 private:
  // A band reaching down from `file_row`: the next display rows lie below it
  // in the file.
  void fill_band(std::int64_t file_row) {
    const std::int64_t rows = std::min(band_.capacity(), file_row + 1);
    const std::int64_t lowest_file_row = file_row + 1 - rows;
    band_.fill(lowest_file_row, rows, [&](std::span<std::uint8_t> bytes) {
      input_.seek(header_.data_offset + static_cast<std::uint64_t>(lowest_file_row) * file_row_bytes_);
      const std::size_t got = input_.read(bytes.data(), bytes.size());
      if (got != bytes.size()) throw CorruptInput(input_.name(), "the file became shorter while it was read");
    });
  }

  InputFile input_;
  Header header_;
  std::size_t file_row_bytes_ = 0;
  using Band = formats::RowBand<std::vector<std::uint8_t>>;
  Band band_;
  std::int64_t next_row_ = 0;
};

}  // namespace

bool looks_like(std::span<const std::uint8_t> first_bytes) {
  return first_bytes.size() >= 3 && first_bytes[0] == 'P' && (first_bytes[1] == 'F' || first_bytes[1] == 'f') &&
         is_whitespace(first_bytes[2]);
}

std::unique_ptr<ImageReader> detail::open_reader(InputFile input, std::size_t band_bytes) {
  input.seek(0);
  Header header = HeaderParser(input).parse();
  return std::make_unique<PfmReader>(std::move(input), std::move(header), band_bytes);
}

std::unique_ptr<ImageReader> open_reader(InputFile input) {
  return detail::open_reader(std::move(input), detail::default_band_bytes);
}

}  // namespace wardtone::pfm
