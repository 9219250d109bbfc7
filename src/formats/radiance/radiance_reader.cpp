// SPDX-License-Identifier: MIT
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "formats/radiance/radiance_detail.hpp"
#include "formats/display_order_spool.hpp"
#include "memory/page_buffer.hpp"
#include "parallel/parallel_for.hpp"
#include "wardtone/core/errors.hpp"
#include "wardtone/formats/radiance.hpp"

namespace wardtone::radiance {
namespace {

// Fewer pixels than this in a band convert on one thread.
constexpr std::int64_t min_parallel_pixels = std::int64_t{1} << 15;

// Rows come straight from the file for the -Y orders. The other orders
// store display rows bottom first or as columns: their scanlines are put in
// display order once, into a spool (memory up to band_bytes, else an
// unlinked temporary file), and every pass reads rows from it. Each file
// scanline is decoded once whatever the order, and memory stays bounded.
class RadianceReader final : public ImageReader {
 public:
  RadianceReader(InputFile input, Header header, std::size_t band_bytes)
      : input_(std::move(input)), header_(std::move(header)), band_bytes_(band_bytes) {
    const bool by_columns = detail::x_major(header_.order);
    file_scanlines_ = by_columns ? header_.width : header_.height;
    scanline_.resize(static_cast<std::size_t>(by_columns ? header_.height : header_.width));
    spooled_ = header_.order != Order::minus_y_plus_x && header_.order != Order::minus_y_minus_x;
  }

  const ImageInfo& info() const override { return header_.info; }
  std::int64_t scanlines_found() const { return scanlines_found_; }

  void read_row(std::span<float> row) override {
    if (row.size() != static_cast<std::size_t>(header_.width) * 3)
      throw std::invalid_argument("read_row: the row needs width * 3 floats");
    if (next_row_ >= header_.height) throw std::logic_error("read_row: past the last row of " + input_.name());
    if (spooled_) {
      display_row_.resize(static_cast<std::size_t>(header_.width));
      fetch_spooled(next_row_, display_row_);
      decode_rgbe(display_row_, row);
    } else {
      record_offset(next_row_);
      detail::decode_scanline(input_, scanline_, next_row_, file_scanlines_);
      record_end(next_row_ + 1);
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

  // The -Y +X order, the usual one, and the spooled orders: the scanlines
  // are decoded (RLE cannot be split) or fetched in turn, then converted to
  // floats on every thread.
  void read_rows(std::span<float> rows) override {
    if (header_.order == Order::minus_y_minus_x) return ImageReader::read_rows(rows);
    const auto width = static_cast<std::size_t>(header_.width);
    if (rows.size() % (width * 3) != 0)
      throw std::invalid_argument("read_rows: the band needs a whole number of rows of width * 3 floats");
    const std::size_t count = rows.size() / (width * 3);
    if (next_row_ + static_cast<std::int64_t>(count) > header_.height)
      throw std::logic_error("read_rows: past the last row of " + input_.name());
    band_scanlines_.reset(count * width);
    std::size_t converted = 0;  // rows already decoded to floats
    if (spooled_) {
      fetch_spooled(next_row_, band_scanlines_);
    } else if (offsets_known() && parallel::usable_threads() > 1) {
      return decode_band_in_parallel(rows, count);
    } else {
      if (parallel::usable_threads() > 1 && static_cast<std::int64_t>(count * width) >= min_parallel_pixels)
        converted = decode_found_scanlines(rows, count);
      for (std::size_t r = converted; r < count; ++r) {
        const std::int64_t row = next_row_ + static_cast<std::int64_t>(r);
        record_offset(row);
        detail::decode_scanline(input_, std::span(band_scanlines_).subspan(r * width, width), row, file_scanlines_);
      }
      record_end(next_row_ + static_cast<std::int64_t>(count));
    }
    parallel::for_each_index(
        static_cast<std::int64_t>(count - converted),
        [&](std::int64_t r, int) {
          const auto row = converted + static_cast<std::size_t>(r);
          decode_rgbe(std::span<const Rgbe>(band_scanlines_).subspan(row * width, width),
                      rows.subspan(row * width * 3, width * 3));
        },
        std::max<std::int64_t>(2, min_parallel_pixels / header_.width));
    next_row_ += static_cast<std::int64_t>(count);
  }

  void restart() override {
    next_row_ = 0;
    // The spool serves every pass; the file is read once.
    if (!spooled_) input_.seek(header_.data_offset);
  }

 private:
  // Where each scanline starts, recorded as the first pass decodes them in
  // turn (run-length scanlines can be found no other way), and where the
  // last ends: later passes cut a band's bytes at these offsets and decode
  // its scanlines on every thread. 8 bytes a row.
  void record_offset(std::int64_t row) { record_offset_at(row, input_.position()); }
  void record_offset_at(std::int64_t row, std::uint64_t offset) {
    if (static_cast<std::size_t>(row) == offsets_.size()) offsets_.push_back(offset);
  }
  void record_end(std::int64_t rows) {
    if (rows == header_.height && offsets_.size() == static_cast<std::size_t>(rows)) offsets_.push_back(input_.position());
  }
  bool offsets_known() const { return offsets_.size() == static_cast<std::size_t>(header_.height) + 1; }

  // Each thread also reads the bytes of the scanlines it decodes: the band
  // read on the calling thread (a copy from the page cache) left the others
  // waiting, 2 ms of a 4096 x 2048 run's 84.
  void decode_band_in_parallel(std::span<float> rows, std::size_t count) {
    const auto first = static_cast<std::size_t>(next_row_);
    const std::uint64_t start = offsets_[first], end = offsets_[first + count];
    band_bytes_read_.reset(static_cast<std::size_t>(end - start));
    decode_read_scanlines(rows, count, start, end, Bytes::to_read);
    next_row_ += static_cast<std::int64_t>(count);
    input_.seek(end);
  }

  enum class Bytes { in_memory, to_read };

  // The band's first `count` scanlines, whose offsets are recorded and whose
  // bytes from `start` to `end` are in band_bytes_read_ (or are read there
  // first, a group of scanlines at a time), decoded and converted on every
  // thread.
  void decode_read_scanlines(std::span<float> rows, std::size_t count, std::uint64_t start, std::uint64_t end,
                             Bytes bytes = Bytes::in_memory) {
    const auto width = static_cast<std::size_t>(header_.width);
    const auto first = static_cast<std::size_t>(next_row_);
    const auto offset_of = [&](std::size_t row) { return row < count ? offsets_[first + row] : end; };
    // Groups of whole scanlines, so that a read is large: four a thread
    // balance the threads as well as single scanlines did. A small band
    // stays on this thread, as it does when its bytes are in memory.
    const auto min_rows = std::max<std::int64_t>(2, min_parallel_pixels / header_.width);
    std::size_t groups = count;
    if (bytes == Bytes::to_read)
      groups = static_cast<std::int64_t>(count) < min_rows
                   ? 1
                   : std::min(count, 4 * static_cast<std::size_t>(parallel::usable_threads()));
    parallel::for_each_index(
        static_cast<std::int64_t>(groups),
        [&](std::int64_t group, int) {
          const std::size_t group_first = count * static_cast<std::size_t>(group) / groups;
          const std::size_t group_end = count * (static_cast<std::size_t>(group) + 1) / groups;
          // The offsets lie within the file as it was opened; one that has
          // become shorter since is read_range's IoError.
          if (bytes == Bytes::to_read) {
            const std::uint64_t at = offset_of(group_first), stop = offset_of(group_end);
            input_.read_range(band_bytes_read_.data() + (at - start), static_cast<std::size_t>(stop - at), at);
          }
          for (std::size_t row = group_first; row < group_end; ++row) {
            const std::uint64_t at = offset_of(row) - start, stop = offset_of(row + 1) - start;
            InputFile scanline = InputFile::from_memory(input_.name(), band_bytes_read_.data() + at,
                                                        static_cast<std::size_t>(stop - at));
            const auto pixels = std::span(band_scanlines_).subspan(row * width, width);
            detail::decode_scanline(scanline, pixels, next_row_ + static_cast<std::int64_t>(row), file_scanlines_);
            decode_rgbe(pixels, rows.subspan(row * width * 3, width * 3));
          }
        },
        bytes == Bytes::to_read ? 2 : min_rows);
  }

  // The first pass on several threads: the band's scanlines are found by
  // their run codes alone (a walk that skips what the codes cover), read in
  // large pieces, and decoded on every thread as a later pass's are.
  // Returns how many rows it did; the first line it cannot find that way
  // (another encoding, malformed, longer than any writer makes one) and the
  // rest of the band are decoded in turn, which reports what is wrong as the
  // first pass always has. The bytes read past the band's last line serve
  // the next band. A line of another encoding ends the search for good
  // (later passes use the recorded offsets): such a file is read in turn,
  // as before, with no piece read ahead.
  std::size_t decode_found_scanlines(std::span<float> rows, std::size_t count) {
    if (!finding_scanlines_) return 0;
    const std::uint64_t start = input_.position();
    std::size_t filled = 0;
    if (lookahead_bytes_ > 0 && lookahead_offset_ == start) {
      std::memmove(band_bytes_read_.data(), band_bytes_read_.data() + lookahead_at_, lookahead_bytes_);
      filled = lookahead_bytes_;
    } else if (!detail::starts_new_rle_scanline(input_.peek(4), header_.width)) {
      finding_scanlines_ = false;
      return 0;
    }
    lookahead_bytes_ = 0;
    const std::size_t longest = detail::max_new_rle_scanline_bytes(header_.width);
    filled = read_expected_band(start, filled, count);
    std::size_t used = 0, found = 0;
    while (found < count) {
      const std::span<const unsigned char> line(band_bytes_read_.data() + used, std::min(filled - used, longest));
      const std::size_t length = detail::new_rle_scanline_bytes(line, header_.width);
      if (length > 0) {
        record_offset_at(next_row_ + static_cast<std::int64_t>(found), start + used);
        used += length;
        ++found;
        continue;
      }
      if (line.size() >= 4 && !detail::starts_new_rle_scanline(line, header_.width)) {
        finding_scanlines_ = false;
        break;
      }
      if (line.size() == longest || start + filled >= input_.size()) break;
      const std::size_t piece = std::max(read_piece_bytes, longest);
      keep_read_bytes(filled, filled + piece);
      input_.seek(start + filled);
      const std::size_t got = input_.read(band_bytes_read_.data() + filled, piece);
      if (got == 0) break;
      filled += got;
    }
    input_.seek(start + used);
    lookahead_at_ = used;
    lookahead_bytes_ = filled - used;
    lookahead_offset_ = start + used;
    decode_read_scanlines(rows, found, start, start + used);
    scanlines_found_ += static_cast<std::int64_t>(found);
    if (found == count && found > 0) {
      last_band_bytes_ = used;
      last_band_rows_ = found;
    }
    return found;
  }

  // The bytes that the band of `count` scanlines from `start` is expected
  // to take (the last band's bytes a row and an eighth, times its rows; for
  // the first, its pixels' RGBE bytes), read on every thread at once into
  // band_bytes_read_ after the `filled` there already. Read by this thread
  // alone in pieces of 1 MiB (a copy from the page cache, and a move of what
  // a piece held past the band), they cost about 7 ms of a 4096 x 2048 run's
  // 90 while the other threads waited; a band that turns out longer reads on
  // in turn.
  // Returns the bytes now in band_bytes_read_.
  std::size_t read_expected_band(std::uint64_t start, std::size_t filled, std::size_t count) {
    const std::uint64_t expected =
        last_band_rows_ > 0
            ? static_cast<std::uint64_t>(last_band_bytes_) * 9 / 8 * count / last_band_rows_
            : static_cast<std::uint64_t>(count) * static_cast<std::uint64_t>(header_.width) * 4;
    const std::uint64_t wanted = std::min(expected, input_.size() - start);
    if (wanted <= filled) return filled;
    keep_read_bytes(filled, static_cast<std::size_t>(wanted));
    const std::size_t to_read = static_cast<std::size_t>(wanted) - filled;
    const std::size_t pieces = std::clamp<std::size_t>(to_read / min_parallel_read_bytes, 1,
                                                       static_cast<std::size_t>(parallel::usable_threads()));
    // Within the file as it was opened: one that has become shorter since
    // is read_range's IoError.
    parallel::for_each_index(static_cast<std::int64_t>(pieces), [&](std::int64_t piece, int) {
      const std::size_t begin = filled + to_read * static_cast<std::size_t>(piece) / pieces;
      const std::size_t end = filled + to_read * (static_cast<std::size_t>(piece) + 1) / pieces;
      input_.read_range(band_bytes_read_.data() + begin, end - begin, start + begin);
    });
    return static_cast<std::size_t>(wanted);
  }

  // Room for `bytes` in band_bytes_read_, keeping its first `kept`.
  void keep_read_bytes(std::size_t kept, std::size_t bytes) {
    if (bytes <= band_bytes_read_.size()) return;
    memory::PageBuffer<unsigned char> grown(std::max(bytes, 2 * band_bytes_read_.size()));
    if (kept > 0) std::memcpy(grown.data(), band_bytes_read_.data(), kept);
    band_bytes_read_ = std::move(grown);
  }

  // Display rows from `first` into `pixels` (whole rows), spooling the
  // file on first use.
  void fetch_spooled(std::int64_t first, std::span<Rgbe> pixels) {
    if (!spool_filled_) fill_spool();
    spool_.get(first, {reinterpret_cast<unsigned char*>(pixels.data()), pixels.size_bytes()});
  }

  static std::span<const unsigned char> bytes_of(std::span<const Rgbe> pixels) {
    return {reinterpret_cast<const unsigned char*>(pixels.data()), pixels.size_bytes()};
  }

  void fill_spool() {
    const std::int64_t width = header_.width, height = header_.height;
    spool_ = formats::DisplayOrderSpool(input_.name(), width, height, sizeof(Rgbe), band_bytes_);
    input_.seek(header_.data_offset);
    if (!detail::x_major(header_.order)) {
      // +Y: file scanline s is display row height - 1 - s.
      const bool minus_x = header_.order == Order::plus_y_minus_x;
      for (std::int64_t scanline = 0; scanline < height; ++scanline) {
        detail::decode_scanline(input_, scanline_, scanline, file_scanlines_);
        if (minus_x) std::ranges::reverse(scanline_);
        spool_.put(0, height - 1 - scanline, bytes_of(scanline_));
      }
    } else {
      // X-major: every file scanline is a display column. Columns are
      // decoded a block at a time and their rows' pieces put in place.
      const bool minus_x = header_.order == Order::minus_x_plus_y || header_.order == Order::minus_x_minus_y;
      const bool minus_y = header_.order == Order::plus_x_minus_y || header_.order == Order::minus_x_minus_y;
      const auto column_bytes = static_cast<std::size_t>(height) * sizeof(Rgbe);
      const std::int64_t block_columns =
          std::clamp<std::int64_t>(static_cast<std::int64_t>(std::min(band_bytes_, max_block_bytes) / column_bytes),
                                   1, width);
      memory::PageBuffer<Rgbe> block(static_cast<std::size_t>(block_columns * height));
      std::vector<Rgbe> piece(static_cast<std::size_t>(block_columns));
      for (std::int64_t first = 0; first < width; first += block_columns) {
        const std::int64_t columns = std::min(block_columns, width - first);
        for (std::int64_t j = 0; j < columns; ++j)
          detail::decode_scanline(input_,
                                  std::span(block).subspan(static_cast<std::size_t>(j * height),
                                                           static_cast<std::size_t>(height)),
                                  first + j, file_scanlines_);
        const std::int64_t x = minus_x ? width - first - columns : first;
        for (std::int64_t row = 0; row < height; ++row) {
          const std::int64_t position = minus_y ? row : height - 1 - row;
          for (std::int64_t i = 0; i < columns; ++i) {
            const std::int64_t column = minus_x ? columns - 1 - i : i;
            piece[static_cast<std::size_t>(i)] = block[static_cast<std::size_t>(column * height + position)];
          }
          spool_.put(x, row, bytes_of(std::span(piece).first(static_cast<std::size_t>(columns))));
        }
      }
    }
    spool_filled_ = true;
  }

  // X-major columns decoded at a time; with the spool's own memory, what
  // the reader holds at most.
  static constexpr std::size_t max_block_bytes = std::size_t{16} << 20;
  // What the first pass reads at a time when it finds scanlines: past
  // InputFile's buffer, so the bytes go straight into the band.
  static constexpr std::size_t read_piece_bytes = std::size_t{1} << 20;
  // Less than this is read by one thread: another costs more than it saves.
  static constexpr std::size_t min_parallel_read_bytes = std::size_t{1} << 18;

  InputFile input_;
  Header header_;
  std::size_t band_bytes_;
  std::int64_t file_scanlines_ = 0;
  std::vector<Rgbe> scanline_;     // one file scanline
  std::vector<Rgbe> display_row_;  // read_row of a spooled order
  memory::PageBuffer<Rgbe> band_scanlines_;  // read_rows: the band's scanlines before conversion
  std::vector<std::uint64_t> offsets_;  // scanline starts, then the end of the last (record_offset)
  memory::PageBuffer<unsigned char> band_bytes_read_;  // a band's scanlines as stored
  // Bytes of band_bytes_read_ from lookahead_at_ on: the file's from
  // lookahead_offset_, read past the last band's last line.
  std::size_t lookahead_at_ = 0, lookahead_bytes_ = 0;
  std::uint64_t lookahead_offset_ = 0;
  bool finding_scanlines_ = true;     // until a line of another encoding
  std::int64_t scanlines_found_ = 0;  // by decode_found_scanlines
  std::size_t last_band_bytes_ = 0;   // the bytes of the last band it found whole,
  std::size_t last_band_rows_ = 0;    // and its rows
  bool spooled_ = false;
  bool spool_filled_ = false;
  formats::DisplayOrderSpool spool_;
  std::int64_t next_row_ = 0;
};

}  // namespace

namespace detail {

std::int64_t scanlines_found_by_their_codes(const ImageReader& reader) {
  const auto* radiance = dynamic_cast<const RadianceReader*>(&reader);
  if (!radiance) throw std::invalid_argument("scanlines_found_by_their_codes: not a Radiance reader");
  return radiance->scanlines_found();
}

std::unique_ptr<ImageReader> open_reader(InputFile input, std::size_t band_bytes) {
  Header header = read_header(input);
  return std::make_unique<RadianceReader>(std::move(input), std::move(header), band_bytes);
}

}  // namespace detail

std::unique_ptr<ImageReader> open_reader(InputFile input) {
  return detail::open_reader(std::move(input), detail::default_band_bytes);
}

}  // namespace wardtone::radiance
