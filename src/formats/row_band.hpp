// SPDX-License-Identifier: MIT
// A band of decoded rows, for readers whose file order is not display order
// (bottom-up, by columns, tiled, in planes): rows are decoded a band at a
// time into memory bounded by the band's capacity, then handed out one by
// one. Readers keep a band across restart(): one holding the top row serves
// the next pass without decoding again.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>
#include <type_traits>
#include <utility>

namespace wardtone::formats {

// Buffer: memory::PageBuffer<T>, never zero-filled (filling a band that is
// then written whole costs time), or std::vector<T>, whose new elements are
// 0 (for a reader that leaves some of them unwritten).
template <typename Buffer>
class RowBand {
 public:
  using value_type = std::remove_pointer_t<decltype(std::declval<Buffer&>().data())>;

  RowBand() = default;
  // Room for `rows` rows of `row_elements` each; at least one row, whatever
  // the caller can afford, and never more than the picture's `height`.
  RowBand(std::int64_t rows, std::int64_t height, std::size_t row_elements)
      : capacity_(std::clamp<std::int64_t>(rows, 1, height)), row_elements_(row_elements) {}

  // As many rows as `band_bytes` holds. With `chunk_rows` (the rows of the
  // file's strips or tiles), a band taller than a chunk and shorter than the
  // picture drops its partial chunk: a chunk across a band boundary is
  // decoded twice.
  static RowBand for_bytes(std::size_t band_bytes, std::int64_t height, std::size_t row_elements,
                           std::int64_t chunk_rows = 0) {
    RowBand band(static_cast<std::int64_t>(band_bytes / (row_elements * sizeof(value_type))), height, row_elements);
    std::int64_t& rows = band.capacity_;
    if (chunk_rows > 0 && rows > chunk_rows && rows < height) rows -= rows % chunk_rows;
    return band;
  }

  std::int64_t capacity() const { return capacity_; }
  bool holds(std::int64_t y) const { return y >= first_ && y < first_ + rows_; }

  // Row y, which the band must hold.
  std::span<const value_type> row(std::int64_t y) const {
    return {buffer_.data() + static_cast<std::size_t>(y - first_) * row_elements_, row_elements_};
  }

  // Rows [first, first + rows), rows at most capacity(), decoded by
  // decode(std::span<value_type>) into the band's rows * row_elements
  // elements. The band holds nothing until decode returns, so a decode
  // that throws leaves no half-written rows to be served.
  template <typename Decode>
  void fill(std::int64_t first, std::int64_t rows, Decode&& decode) {
    rows_ = 0;
    const std::size_t size = static_cast<std::size_t>(rows) * row_elements_;
    if constexpr (requires(Buffer& buffer) { buffer.reset(size); })
      buffer_.reset(size);
    else
      buffer_.resize(size);
    std::forward<Decode>(decode)(std::span<value_type>(buffer_.data(), size));
    first_ = first;
    rows_ = rows;
  }

 private:
  Buffer buffer_;
  std::int64_t capacity_ = 1;
  std::size_t row_elements_ = 0;
  std::int64_t first_ = 0;
  std::int64_t rows_ = 0;  // 0: no valid band
};

}  // namespace wardtone::formats
