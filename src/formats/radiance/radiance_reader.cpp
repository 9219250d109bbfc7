// SPDX-License-Identifier: MIT
#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "formats/radiance/radiance_detail.hpp"
#include "formats/row_band.hpp"
#include "memory/page_buffer.hpp"
#include "parallel/parallel_for.hpp"
#include "wardtone/formats/radiance.hpp"

namespace wardtone::radiance {
namespace {

// Fewer pixels than this in a band convert on one thread.
constexpr std::int64_t min_parallel_pixels = std::int64_t{1} << 15;

// Rows come straight from the file for the -Y orders. The other orders
// store display rows bottom first or as columns, so rows are assembled in
// bands of at most band_bytes, re-reading the file from its first scanline
// for each band: memory stays bounded and the picture is never held whole.
class RadianceReader final : public ImageReader {
 public:
  RadianceReader(InputFile input, Header header, std::size_t band_bytes)
      : input_(std::move(input)), header_(std::move(header)) {
    const bool by_columns = detail::x_major(header_.order);
    file_scanlines_ = by_columns ? header_.width : header_.height;
    scanline_.resize(static_cast<std::size_t>(by_columns ? header_.height : header_.width));
    banded_ = header_.order != Order::minus_y_plus_x && header_.order != Order::minus_y_minus_x;
    if (banded_) band_ = Band::for_bytes(band_bytes, header_.height, static_cast<std::size_t>(header_.width) * 3);
  }

  const ImageInfo& info() const override { return header_.info; }

  void read_row(std::span<float> row) override {
    if (row.size() != static_cast<std::size_t>(header_.width) * 3)
      throw std::invalid_argument("read_row: the row needs width * 3 floats");
    if (next_row_ >= header_.height) throw std::logic_error("read_row: past the last row of " + input_.name());
    if (banded_) {
      if (!band_.holds(next_row_)) fill_band(next_row_);
      std::ranges::copy(band_.row(next_row_), row.begin());
    } else {
      detail::decode_scanline(input_, scanline_, next_row_, file_scanlines_);
      if (header_.order == Order::minus_y_plus_x) {
        decode_rgbe(scanline_, row);
      } else {
        const std::size_t width = scanline_.size();
        for (std::size_t column = 0; column < width; ++column)
          detail::decode_pixel(scanline_[width - 1 - column], &row[3 * column]);
      }
    }
    ++next_row_;
  }

  // The -Y +X order, the usual one: the scanlines are decoded in turn (RLE
  // cannot be split), then converted to floats on every thread.
  void read_rows(std::span<float> rows) override {
    if (header_.order != Order::minus_y_plus_x) return ImageReader::read_rows(rows);
    const auto width = static_cast<std::size_t>(header_.width);
    if (rows.size() % (width * 3) != 0)
      throw std::invalid_argument("read_rows: the band needs a whole number of rows of width * 3 floats");
    const std::size_t count = rows.size() / (width * 3);
    if (next_row_ + static_cast<std::int64_t>(count) > header_.height)
      throw std::logic_error("read_rows: past the last row of " + input_.name());
    band_scanlines_.reset(count * width);
    for (std::size_t r = 0; r < count; ++r)
      detail::decode_scanline(input_, std::span(band_scanlines_).subspan(r * width, width),
                              next_row_ + static_cast<std::int64_t>(r), file_scanlines_);
    parallel::for_each_index(
        static_cast<std::int64_t>(count),
        [&](std::int64_t r, int) {
          const auto row = static_cast<std::size_t>(r);
          decode_rgbe(std::span<const Rgbe>(band_scanlines_).subspan(row * width, width),
                      rows.subspan(row * width * 3, width * 3));
        },
        std::max<std::int64_t>(2, min_parallel_pixels / header_.width));
    next_row_ += static_cast<std::int64_t>(count);
  }

  void restart() override {
    next_row_ = 0;
    // A band holding the top row stays valid: a picture within one band
    // is decoded once for both passes.
    if (!banded_) input_.seek(header_.data_offset);
  }

 private:
  void fill_band(std::int64_t first_row) {
    const std::int64_t width = header_.width, height = header_.height;
    const std::int64_t rows = std::min(band_.capacity(), height - first_row);
    const std::int64_t last_row = first_row + rows - 1;
    const auto row_floats = static_cast<std::size_t>(width) * 3;
    band_.fill(first_row, rows, [&](std::span<float> band) {
      input_.seek(header_.data_offset);
      if (!detail::x_major(header_.order)) {
        // +Y: file scanline s is display row height - 1 - s; the band's rows
        // are the last scanlines read, so reading stops after them.
        const bool minus_x = header_.order == Order::plus_y_minus_x;
        const std::int64_t first_needed = height - 1 - last_row;
        for (std::int64_t scanline = 0; scanline <= height - 1 - first_row; ++scanline) {
          detail::decode_scanline(input_, scanline_, scanline, file_scanlines_);
          if (scanline < first_needed) continue;
          float* out = &band[static_cast<std::size_t>(height - 1 - scanline - first_row) * row_floats];
          const std::size_t length = scanline_.size();
          for (std::size_t position = 0; position < length; ++position) {
            const std::size_t column = minus_x ? length - 1 - position : position;
            detail::decode_pixel(scanline_[position], out + 3 * column);
          }
        }
      } else {
        // X-major: every file scanline is a display column crossing every band.
        const bool minus_x = header_.order == Order::minus_x_plus_y || header_.order == Order::minus_x_minus_y;
        const bool minus_y = header_.order == Order::plus_x_minus_y || header_.order == Order::minus_x_minus_y;
        for (std::int64_t scanline = 0; scanline < width; ++scanline) {
          detail::decode_scanline(input_, scanline_, scanline, file_scanlines_);
          const std::int64_t column = minus_x ? width - 1 - scanline : scanline;
          float* out = &band[static_cast<std::size_t>(column) * 3];
          for (std::int64_t row = first_row; row <= last_row; ++row) {
            const std::int64_t position = minus_y ? row : height - 1 - row;
            detail::decode_pixel(scanline_[static_cast<std::size_t>(position)], out);
            out += row_floats;
          }
        }
      }
    });
  }

  InputFile input_;
  Header header_;
  std::int64_t file_scanlines_ = 0;
  std::vector<Rgbe> scanline_;
  memory::PageBuffer<Rgbe> band_scanlines_;  // read_rows: the band's scanlines before conversion
  bool banded_ = false;
  using Band = formats::RowBand<memory::PageBuffer<float>>;
  Band band_;
  std::int64_t next_row_ = 0;
};

}  // namespace

namespace detail {

std::unique_ptr<ImageReader> open_reader(InputFile input, std::size_t band_bytes) {
  Header header = read_header(input);
  return std::make_unique<RadianceReader>(std::move(input), std::move(header), band_bytes);
}

}  // namespace detail

std::unique_ptr<ImageReader> open_reader(InputFile input) {
  return detail::open_reader(std::move(input), detail::default_band_bytes);
}

}  // namespace wardtone::radiance
