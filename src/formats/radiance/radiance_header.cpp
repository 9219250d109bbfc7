// SPDX-License-Identifier: MIT
#include <charconv>
#include <cmath>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "formats/radiance/radiance_detail.hpp"
#include "wardtone/core/color.hpp"
#include "wardtone/core/view.hpp"
#include "wardtone/core/errors.hpp"
#include "wardtone/formats/radiance.hpp"

namespace wardtone::radiance {
namespace {

// Generous for real headers (pcompos histories run to a few KiB), small
// enough that a binary file fed by mistake fails fast.
constexpr std::size_t max_line_bytes = std::size_t{64} << 10;
constexpr std::uint64_t max_header_bytes = std::uint64_t{1} << 20;

// Radiance's WHTEFFICACY: lm/W of its equal-energy white, for RGBE files.
constexpr double white_efficacy = 179.0;

bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r'; }

std::string_view trim(std::string_view text) {
  while (!text.empty() && is_blank(text.front())) text.remove_prefix(1);
  while (!text.empty() && is_blank(text.back())) text.remove_suffix(1);
  return text;
}

// Exactly `count` numbers separated by blanks, nothing else. from_chars,
// unlike strtod, ignores the locale.
std::optional<std::vector<double>> parse_numbers(std::string_view text, std::size_t count) {
  std::vector<double> numbers;
  const char* cursor = text.data();
  const char* end = text.data() + text.size();
  for (;;) {
    while (cursor < end && is_blank(*cursor)) ++cursor;
    if (cursor == end) break;
    if (*cursor == '+') ++cursor;
    double value = 0.0;
    auto [next, error] = std::from_chars(cursor, end, value);
    if (error != std::errc() || (next < end && !is_blank(*next))) return std::nullopt;
    numbers.push_back(value);
    cursor = next;
  }
  if (numbers.size() != count) return std::nullopt;
  return numbers;
}

class HeaderParser {
 public:
  explicit HeaderParser(InputFile& input) : input_(input), start_(input.position()) {}

  Header parse() {
    read_header_lines();
    read_resolution_line();
    fill_info();
    check_size();
    return std::move(header_);
  }

 private:
  [[noreturn]] void fail(const std::string& message) const { throw CorruptInput(input_.name(), message); }

  // One line without its newline; nullopt at the end of the file before any byte.
  std::optional<std::string> read_line(bool& terminated) {
    std::string line;
    terminated = false;
    for (;;) {
      const int byte = input_.get();
      if (byte < 0) break;
      if (input_.position() - start_ > max_header_bytes)
        throw CorruptInput(input_.name(), "header longer than 1 MiB: not a Radiance picture, or a broken one");
      if (byte == '\n') {
        terminated = true;
        break;
      }
      if (byte == 0)
        fail("binary data (a NUL byte at offset " + std::to_string(input_.position() - 1) +
             ") in the header: not a Radiance picture, or a broken one");
      if (line.size() >= max_line_bytes) fail("header line longer than 64 KiB: '" + detail::quote(line) + "'");
      line += static_cast<char>(byte);
    }
    if (!terminated && line.empty()) return std::nullopt;
    return line;
  }

  void read_header_lines() {
    bool first = true;
    for (;;) {
      bool terminated = false;
      std::optional<std::string> line = read_line(terminated);
      if (!terminated) fail("truncated header: the file ends before the empty line that closes the header");
      if (!line->empty() && line->back() == '\r') line->pop_back();
      if (line->empty()) return;
      const bool signature_place = first;
      first = false;
      if (signature_place && line->starts_with("#?")) {
        const std::string_view signature = trim(*line);
        if (signature != "#?RADIANCE" && signature != "#?RGBE")
          fail("bad signature '" + detail::quote(*line) + "': expected #?RADIANCE or #?RGBE");
        continue;
      }
      // Tab-indented lines are headers of input pictures nested by
      // pcompos and the like; they describe those inputs, not this file.
      if (line->front() == '\t') continue;
      apply(*line);
    }
  }

  void apply(const std::string& line) {
    const std::string_view text = line;
    auto value_of = [&](std::string_view key) -> std::optional<std::string_view> {
      if (!text.starts_with(key)) return std::nullopt;
      return text.substr(key.size());
    };
    if (auto value = value_of("FORMAT=")) {
      const std::string_view format = trim(*value);
      if (format == "32-bit_rle_rgbe") {
        header_.xyze = false;
      } else if (format == "32-bit_rle_xyze") {
        header_.xyze = true;
      } else {
        throw Unsupported(input_.name(), "unknown FORMAT '" + detail::quote(format) +
                                             "': expected 32-bit_rle_rgbe or 32-bit_rle_xyze");
      }
    } else if (auto exposure = value_of("EXPOSURE=")) {
      header_.info.exposure *= positive_factors(*exposure, 1, line)[0];
    } else if (auto colorcorr = value_of("COLORCORR=")) {
      const std::vector<double> factors = positive_factors(*colorcorr, 3, line);
      for (std::size_t c = 0; c < 3; ++c) header_.info.colorcorr[c] *= factors[c];
    } else if (auto primaries = value_of("PRIMARIES=")) {
      primaries_line_ = line;
      primaries_ = std::nullopt;
      if (auto numbers = parse_numbers(*primaries, 8)) {
        const std::vector<double>& n = *numbers;
        Primaries parsed{{n[0], n[1]}, {n[2], n[3]}, {n[4], n[5]}, {n[6], n[7]}};
        if (rgb_to_xyz(parsed)) primaries_ = parsed;
      }
    } else if (auto aspect = value_of("PIXASPECT=")) {
      // Only geometry depends on it, so a bad one is survivable.
      auto number = parse_numbers(*aspect, 1);
      if (number && std::isfinite((*number)[0]) && (*number)[0] > 0.0) {
        header_.info.pixel_aspect *= (*number)[0];
      } else {
        header_.info.warnings.push_back("ignored unusable '" + detail::quote(line) + "'");
      }
    } else if (auto view = value_of("VIEW=")) {
      // Radiance applies VIEW lines in turn, later options overriding;
      // check_view says what of them cannot be used, once all are read.
      const std::string_view options = trim(*view);
      if (!options.empty()) {
        if (!header_.info.view.empty()) header_.info.view += ' ';
        header_.info.view += options;
      }
    } else if (auto software = value_of("SOFTWARE=")) {
      header_.info.software = trim(*software);
    }
  }

  std::vector<double> positive_factors(std::string_view text, std::size_t count, const std::string& line) const {
    auto numbers = parse_numbers(text, count);
    const std::string key = line.substr(0, line.find('='));
    if (!numbers)
      fail("bad " + key + " line '" + detail::quote(line) + "': expected " + std::to_string(count) +
           (count == 1 ? " number" : " numbers"));
    for (double number : *numbers)
      if (!std::isfinite(number) || number <= 0.0)
        fail(key + " must be a positive finite number: '" + detail::quote(line) + "'");
    return *numbers;
  }

  void read_resolution_line() {
    bool terminated = false;
    std::optional<std::string> line = read_line(terminated);
    if (!line) fail("truncated header: the file ends before the resolution line");
    if (!parse_resolution(*line))
      fail("bad resolution line '" + detail::quote(*line) + "': expected one like '-Y 480 +X 640'");
    header_.data_offset = input_.position();
  }

  // "-Y N +X M" and its seven relatives, blanks between and after the tokens.
  bool parse_resolution(std::string_view line) {
    std::string_view rest = line;
    auto skip_blanks = [&rest]() {
      std::size_t count = 0;
      while (count < rest.size() && is_blank(rest[count])) ++count;
      rest.remove_prefix(count);
      return count > 0;
    };
    auto axis = [&rest](char& sign, char& name) {
      if (rest.size() < 2 || (rest[0] != '-' && rest[0] != '+') || (rest[1] != 'X' && rest[1] != 'Y')) return false;
      sign = rest[0];
      name = rest[1];
      rest.remove_prefix(2);
      return true;
    };
    auto number = [&rest](std::int64_t& value) {
      std::size_t digits = 0;
      value = 0;
      while (digits < rest.size() && rest[digits] >= '0' && rest[digits] <= '9') {
        value = value * 10 + (rest[digits] - '0');
        if (value > 0x7fffffff) return false;
        ++digits;
      }
      rest.remove_prefix(digits);
      return digits > 0 && value > 0;
    };
    char slow_sign = 0, slow_name = 0, fast_sign = 0, fast_name = 0;
    std::int64_t slow_count = 0, fast_count = 0;
    skip_blanks();
    if (!axis(slow_sign, slow_name) || !skip_blanks() || !number(slow_count) || !skip_blanks() ||
        !axis(fast_sign, fast_name) || slow_name == fast_name || !skip_blanks() || !number(fast_count))
      return false;
    skip_blanks();
    if (!rest.empty()) return false;

    const bool y_major = slow_name == 'Y';
    header_.width = y_major ? fast_count : slow_count;
    header_.height = y_major ? slow_count : fast_count;
    const bool minus_x = (y_major ? fast_sign : slow_sign) == '-';
    const bool minus_y = (y_major ? slow_sign : fast_sign) == '-';
    if (y_major) {
      if (minus_y)
        header_.order = minus_x ? Order::minus_y_minus_x : Order::minus_y_plus_x;
      else
        header_.order = minus_x ? Order::plus_y_minus_x : Order::plus_y_plus_x;
    } else {
      if (minus_x)
        header_.order = minus_y ? Order::minus_x_minus_y : Order::minus_x_plus_y;
      else
        header_.order = minus_y ? Order::plus_x_minus_y : Order::plus_x_plus_y;
    }
    return true;
  }

  // The view is geometry only, so an unusable value (NaN, an angle the view
  // type cannot have, an absurd shift) is survivable: it is reported here
  // and parse_radiance_view leaves it out wherever the view is used.
  void check_view() {
    ImageInfo& info = header_.info;
    if (info.view.empty()) return;
    std::vector<std::string> problems;
    parse_radiance_view(info.view, radiance_default_view(), &problems);
    for (const std::string& problem : problems) info.warnings.push_back(detail::quote(problem, 400));
  }

  void fill_info() {
    ImageInfo& info = header_.info;
    check_view();
    info.width = header_.width;
    info.height = header_.height;
    info.absolute = true;
    if (header_.xyze) {
      // The channels are CIE XYZ by definition; a PRIMARIES line there is a
      // leftover of some conversion, so it is reported and not used.
      info.format = "radiance-xyze";
      info.layout = {"channels X Y Z, 8-bit mantissas with a shared exponent (XYZE)"};
      info.primaries = xyz_primaries;
      if (primaries_line_)
        info.warnings.push_back("ignored '" + detail::quote(*primaries_line_) + "': an XYZE picture stores CIE XYZ");
    } else {
      info.format = "radiance-rgbe";
      info.layout = {"channels R G B, 8-bit mantissas with a shared exponent (RGBE)"};
      info.primaries = primaries_.value_or(radiance_primaries);
      if (primaries_line_ && !primaries_)
        info.warnings.push_back("unusable '" + detail::quote(*primaries_line_) +
                                "': using Radiance's default primaries");
    }
    // XYZE keeps the 179 lm/W inside EXPOSURE (ra_xyze folds it in), so Y is cd/m² already.
    const double efficacy = header_.xyze ? 1.0 : white_efficacy;
    for (std::size_t c = 0; c < 3; ++c) {
      info.to_absolute[c] = efficacy / (info.exposure * info.colorcorr[c]);
      // Each factor was checked, but many lines could still multiply to 0 or infinity.
      if (!std::isfinite(info.to_absolute[c]) || info.to_absolute[c] <= 0.0)
        fail("the EXPOSURE and COLORCORR lines multiply to an unusable factor");
    }
  }

  // Refuses a claimed size the file cannot hold, before any pixel memory exists.
  void check_size() const {
    const std::int64_t width = header_.width, height = header_.height;
    const std::string size = std::to_string(width) + " x " + std::to_string(height);
    if (width > detail::max_dimension || height > detail::max_dimension)
      throw LimitExceeded(input_.name(), "a " + size + " picture: more than " + std::to_string(detail::max_dimension) +
                                             " pixels per side");
    if (width * height > detail::max_pixels)
      throw LimitExceeded(input_.name(), "a " + size + " picture: more than 2^40 pixels");
    const bool by_columns = detail::x_major(header_.order);
    const std::int64_t scanlines = by_columns ? width : height;
    const std::int64_t scanline_length = by_columns ? height : width;
    const std::uint64_t needed = static_cast<std::uint64_t>(scanlines) * detail::min_scanline_bytes(scanline_length);
    const std::uint64_t available = input_.size() - header_.data_offset;
    if (needed > available)
      fail("truncated: a " + size + " picture needs at least " + std::to_string(needed) +
           " bytes of pixel data, the file has " + std::to_string(available) + " after its header (" +
           std::to_string(input_.size()) + " bytes in all)");
    if (static_cast<double>(width * height) >
        static_cast<double>(detail::max_pixels_per_byte) * static_cast<double>(available))
      throw LimitExceeded(input_.name(), "a " + size + " picture cannot come from " + std::to_string(available) +
                                             " bytes of pixel data: more than " +
                                             std::to_string(detail::max_pixels_per_byte) +
                                             " pixels a byte takes old-RLE runs longer than any writer makes");
  }

  InputFile& input_;
  std::uint64_t start_;
  Header header_;
  std::optional<std::string> primaries_line_;
  std::optional<Primaries> primaries_;
};

}  // namespace

Header read_header(InputFile& input) { return HeaderParser(input).parse(); }

}  // namespace wardtone::radiance
