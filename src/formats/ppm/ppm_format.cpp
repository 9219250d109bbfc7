// SPDX-License-Identifier: MIT
// Two rows, one writer: PGM is PPM's grey form.
#include <array>

#include "formats/format_rows.hpp"
#include "wardtone/formats/ppm.hpp"

namespace wardtone::format_rows {
namespace {

constexpr std::array<std::string_view, 1> ppm_aliases{"ppm"};
constexpr std::array<std::string_view, 1> pgm_aliases{"pgm"};

template <bool grey>
std::unique_ptr<ImageWriter> make_writer(ByteSink& output, const WriterRequest& request) {
  ppm::WriterSettings settings;
  settings.width = request.width;
  settings.height = request.height;
  settings.bits = request.encoding.bits;
  settings.grey = grey;
  settings.comment = request.software + ": " + request.description;
  return ppm::make_writer(output, settings);
}

const FormatRow ppm_row{.name = "ppm",
                        .aliases = ppm_aliases,
                        .make_writer = make_writer<false>,
                        .samples = SampleType::uint8,
                        .holds_16_bits = true};
const FormatRow pgm_row{.name = "pgm",
                        .aliases = pgm_aliases,
                        .make_writer = make_writer<true>,
                        .samples = SampleType::uint8,
                        .holds_16_bits = true};

}  // namespace

const FormatRow& ppm() { return ppm_row; }
const FormatRow& pgm() { return pgm_row; }

}  // namespace wardtone::format_rows
