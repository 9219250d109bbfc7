// SPDX-License-Identifier: MIT
#include "wardtone/formats/format_table.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <stdexcept>

#include "formats/format_rows.hpp"
#include "wardtone/core/errors.hpp"
#include "wardtone/formats/reader_adjustments.hpp"

namespace wardtone {
namespace {

bool same_name(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) == std::tolower(static_cast<unsigned char>(y));
         });
}

std::string_view extension_of(std::string_view path) {
  const auto slash = path.find_last_of('/');
  const auto dot = path.find_last_of('.');
  if (dot == std::string_view::npos || (slash != std::string_view::npos && dot < slash)) return {};
  return path.substr(dot + 1);
}

}  // namespace

std::span<const FormatRow* const> format_table() {
  // Readers first, in the order their list is printed; then the writers
  // that read nothing.
  static const auto table = std::to_array<const FormatRow*>({
      &format_rows::radiance(),
#if WARDTONE_WITH_OPENEXR
      &format_rows::openexr(),
#endif
#if WARDTONE_WITH_TIFF
      &format_rows::tiff(),
#endif
      &format_rows::pfm(),
      &format_rows::png(),
#if WARDTONE_WITH_JPEG
      &format_rows::jpeg(),
#endif
#if WARDTONE_WITH_AVIF
      &format_rows::avif(),
#endif
#if WARDTONE_WITH_JXL
      &format_rows::jxl(),
#endif
      &format_rows::ppm(),
      &format_rows::pgm(),
  });
  return table;
}

const FormatRow* find_format(std::string_view name) {
  for (const FormatRow* row : format_table())
    for (std::string_view alias : row->aliases)
      if (same_name(alias, name)) return row;
  return nullptr;
}

const FormatRow* output_format_for_path(std::string_view path) {
  const std::string_view extension = extension_of(path);
  if (extension.empty()) return nullptr;
  const FormatRow* row = find_format(extension);
  return row && row->writes() ? row : nullptr;
}

std::string output_format_names() {
  std::string names;
  for (const FormatRow* row : format_table()) {
    if (!row->writes()) continue;
    if (!names.empty()) names += ", ";
    names += row->name;
  }
  return names;
}

std::string supported_input_formats() {
  std::vector<std::string_view> readers;
  for (const FormatRow* row : format_table())
    if (row->reads()) readers.push_back(row->read_description);
  std::string text;
  for (std::size_t i = 0; i < readers.size(); ++i) {
    if (i > 0) text += i + 1 == readers.size() ? " and " : ", ";
    text += readers[i];
  }
  return text;
}

int format_option(const FormatRow& row, const WriterRequest& request, std::string_view name) {
  for (const FormatOption& option : row.options) {
    if (option.name != name) continue;
    const auto given = request.options.find(name);
    if (given == request.options.end()) return option.default_value;
    if (given->second < option.min || given->second > option.max)
      throw InvalidSetting(fmt::format("--{}", name),
                           fmt::format("must be {}..{}, not {}", option.min, option.max, given->second));
    return given->second;
  }
  throw std::logic_error(fmt::format("format {} has no option {}", row.name, name));
}

const FormatRow* detect_input_format(std::span<const std::uint8_t> first_bytes) {
  const auto bytes = first_bytes.first(std::min(first_bytes.size(), format_detection_bytes));
  // Signatures first: a heuristic could mistake another format's text header for its own.
  for (bool heuristic : {false, true})
    for (const FormatRow* row : format_table())
      if (row->reads() && row->detect && row->heuristic_detection == heuristic && row->detect(bytes)) return row;
  return nullptr;
}

const FormatRow* detect_input_format(InputFile& input) {
  std::array<std::uint8_t, format_detection_bytes> buffer{};
  const std::uint64_t start = input.position();
  input.seek(0);
  const std::size_t got = input.read(buffer.data(), buffer.size());
  input.seek(start);
  return detect_input_format(std::span<const std::uint8_t>(buffer.data(), got));
}

namespace {
[[noreturn]] void refuse_unknown_format(const std::string& subject) {
  throw Unsupported(subject, "not a picture wardtone reads; it reads " + supported_input_formats());
}
}  // namespace

void require_readable_start(const std::string& subject, std::span<const std::uint8_t> first_bytes) {
  if (!first_bytes.empty() && !detect_input_format(first_bytes)) refuse_unknown_format(subject);
}

std::unique_ptr<ImageReader> open_image(InputFile input, const ReaderOptions& options) {
  const FormatRow* format = detect_input_format(input);
  if (!format) {
    if (input.size() == 0) throw CorruptInput(input.name(), "the file is empty");
    refuse_unknown_format(input.name());
  }
  const std::string name = input.name();
  std::unique_ptr<ImageReader> reader = format->open_reader(std::move(input), options);
  const ImageInfo& info = reader->info();
  // Compared in floating point: the product of two sides may not fit 64 bits.
  if (static_cast<double>(info.width) * static_cast<double>(info.height) > static_cast<double>(options.max_pixels))
    throw LimitExceeded(name, fmt::format("the picture is {}x{}, more than --max-pixels {} allows", info.width,
                                          info.height, options.max_pixels));
  return adjust_reader(std::move(reader), options);
}

std::unique_ptr<ImageWriter> make_image_writer(ByteSink& output, const FormatRow& format,
                                               const WriterRequest& request) {
  if (!format.writes()) throw Unsupported(output.name(), fmt::format("wardtone does not write {}", format.name));
  return format.make_writer(output, request);
}

}  // namespace wardtone
