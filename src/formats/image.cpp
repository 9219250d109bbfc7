// SPDX-License-Identifier: MIT
#include "wardtone/formats/image.hpp"

#include <stdexcept>

namespace wardtone {

void ImageReader::read_rows(std::span<float> rows) {
  const auto row_floats = static_cast<std::size_t>(info().width) * 3;
  if (row_floats == 0 || rows.size() % row_floats != 0)
    throw std::invalid_argument("read_rows: the band needs a whole number of rows of width * 3 floats");
  for (std::size_t offset = 0; offset < rows.size(); offset += row_floats) read_row(rows.subspan(offset, row_floats));
}

void ImageWriter::write_rows(std::span<const std::byte> rows, std::size_t count) {
  if (count == 0) return;
  if (rows.size() % count != 0) throw std::invalid_argument("write_rows: the band must hold `count` equal rows");
  const std::size_t row_bytes = rows.size() / count;
  for (std::size_t offset = 0; offset < rows.size(); offset += row_bytes) write_row(rows.subspan(offset, row_bytes));
}

}  // namespace wardtone
