// SPDX-License-Identifier: MIT
#include <array>

#include "formats/format_rows.hpp"
#include "wardtone/formats/pfm.hpp"

namespace wardtone::format_rows {
namespace {

constexpr std::array<std::string_view, 1> aliases{"pfm"};

std::unique_ptr<ImageReader> open_reader(InputFile input, const ReaderOptions&) {
  return pfm::open_reader(std::move(input));
}

const FormatRow row{.name = "pfm",
                    .aliases = aliases,
                    .read_description = "PFM",
                    .detect = pfm::looks_like,
                    .open_reader = open_reader};

}  // namespace

const FormatRow& pfm() { return row; }

}  // namespace wardtone::format_rows
