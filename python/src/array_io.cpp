// SPDX-License-Identifier: MIT
#include "array_io.hpp"

#include <cstring>
#include <stdexcept>

namespace wardtone::python {

void Float64RowsReader::read_row(std::span<float> row) {
  if (next_row_ >= info_.height) throw std::logic_error("Float64RowsReader: read past the last row");
  const double* in = pixels_ + static_cast<std::size_t>(next_row_) * row.size();
  for (std::size_t i = 0; i < row.size(); ++i) row[i] = static_cast<float>(in[i]);
  ++next_row_;
}

void BufferWriter::write_row(std::span<const std::byte> row) {
  if (row.size() != row_bytes_) throw std::invalid_argument("BufferWriter: a row of the wrong size");
  if (rows_ >= height_) throw std::logic_error("BufferWriter: a row past the last");
  std::memcpy(buffer_ + static_cast<std::size_t>(rows_) * row_bytes_, row.data(), row_bytes_);
  ++rows_;
}

}  // namespace wardtone::python
