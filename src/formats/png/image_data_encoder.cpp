// SPDX-License-Identifier: MIT
#include "formats/png/image_data_encoder.hpp"

#include <isa-l/crc.h>
#include <isa-l/igzip_lib.h>
#include <zlib.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cstring>
#include <memory>
#include <new>
#include <span>
#include <utility>
#include <stdexcept>

#include "parallel/parallel_for.hpp"

namespace wardtone::png::detail {
namespace {

// About this much raw image data per strip: large enough that restarting the
// compressor's window at each strip costs a fraction of a percent in size
// (measured in bench/), small enough that a batch of strips for every
// thread stays in cache-sized memory.
constexpr std::size_t strip_target_bytes = std::size_t{256} << 10;

// A strip is never less than a row, and a batch of strips is held twice
// over (the rows, then compressed): with very wide rows (2^22 pixels are
// 12 MiB a row) two strips per thread would make the writer's memory grow
// with width times threads. Batches of rows longer than the strip
// target hold at most this much raw data, or one strip.
constexpr std::size_t wide_batch_bytes = std::size_t{16} << 20;

// Level 1, the default, is ISA-L's fastest deflate (igzip level 1) instead
// of zlib: zlib's Huffman coder bounds it at about 55 Mpx/s per thread even
// with its run-length strategy, while igzip compresses the same strips 3.4
// to 4.6x faster (measured on the benchmark picture and six public
// renderings and photographs; sizes from -26% to +10% against zlib's
// run-length strategy, smaller than zlib's level 2 on all but one). igzip
// ends a piece with the same sync flush as zlib. Levels 2..9 keep zlib's
// meaning, for smooth synthetic pictures that repeat; 0 stores.
constexpr int igzip_level = 1;
constexpr int igzip_engine_level = 1;

constexpr std::array<unsigned char, 4> idat_type{'I', 'D', 'A', 'T'};
// One fixed filter: libpng's adaptive choice tries every filter on every row
// and keeps the smallest; on a smooth, slightly noisy 3 Mpx picture at zlib
// level 2 that cost 1.65x the encode time for 5% less size. SUB and UP
// tied (within 0.5%, same speed), Paeth was slower and larger; SUB needs
// no previous row.
constexpr std::uint8_t sub_filter = 1;

void put_u32(unsigned char* out, std::uint32_t value) {
  out[0] = static_cast<unsigned char>(value >> 24);
  out[1] = static_cast<unsigned char>(value >> 16);
  out[2] = static_cast<unsigned char>(value >> 8);
  out[3] = static_cast<unsigned char>(value);
}

// zlib's own header for the level (RFC 1950: CMF 0x78 = deflate with a
// 32 KiB window; FLEVEL is informative; FCHECK makes it a multiple of 31).
std::array<unsigned char, 2> zlib_header(int level) {
  const unsigned flevel = level < 2 ? 0 : level < 6 ? 1 : level == 6 ? 2 : 3;
  unsigned header = 0x7800u | (flevel << 6);
  header += 31 - header % 31;
  return {static_cast<unsigned char>(header >> 8), static_cast<unsigned char>(header & 0xff)};
}

// PNG's SUB filter, in place: each byte minus the byte one pixel to its
// left, from the right end so that every left neighbour is still raw;
// 16-bit samples are swapped to big-endian first. `slot` is the filter type
// byte, then the row.
void filter_row(unsigned char* slot, std::size_t row_bytes, std::size_t bytes_per_pixel, bool swap_bytes) {
  slot[0] = sub_filter;
  unsigned char* row = slot + 1;
  if (swap_bytes)
    for (std::size_t i = 0; i + 1 < row_bytes; i += 2) std::swap(row[i], row[i + 1]);
  // Blocks from the right end, each computed whole before it is stored:
  // its left neighbours are then still raw, and the loop over a block
  // vectorises (a byte at a time from the right does not).
  constexpr std::size_t block = 64;
  unsigned char difference[block];
  for (std::size_t end = row_bytes; end > bytes_per_pixel;) {
    const std::size_t begin = end - bytes_per_pixel > block ? end - block : bytes_per_pixel;
    for (std::size_t i = begin; i < end; ++i)
      difference[i - begin] = static_cast<unsigned char>(row[i] - row[i - bytes_per_pixel]);
    std::memcpy(row + begin, difference, end - begin);
    end = begin;
  }
}

}  // namespace

struct ImageDataEncoder::Compressor {
  int level;
  z_stream stream{};
  // Left unfilled too (82 KiB, mostly igzip's history buffer):
  // isal_deflate_init sets what a stream reads before it writes.
  isal_zstream igzip;
  // igzip's hash tables and tokens, for its levels above 0: left unfilled,
  // since igzip clears what it uses of them at every stream's start (as
  // much of the hash table as the stream's size needs), and zero-filling
  // them first cost an 8 x 8 picture's run 66 page faults of its 498.
  std::unique_ptr<std::uint8_t[]> igzip_buffer;

  explicit Compressor(int compression_level) : level(compression_level) {
    if (level == igzip_level) {
      igzip_buffer.reset(new std::uint8_t[ISAL_DEF_LVL1_DEFAULT]);
    } else if (deflateInit2(&stream, level, Z_DEFLATED, -15, 8, Z_DEFAULT_STRATEGY) != Z_OK) {
      throw std::bad_alloc();
    }
  }
  Compressor(const Compressor&) = delete;
  Compressor& operator=(const Compressor&) = delete;
  ~Compressor() {
    if (level != igzip_level) deflateEnd(&stream);
  }

  // Raw deflate of `filtered` into chunk[chunk_bytes...]: ends with a sync
  // flush, or finishes the stream for the last strip. The last 4 bytes of
  // `chunk` stay free for the CRC.
  void deflate_into(std::span<unsigned char> filtered, memory::GrowingBytes& chunk, std::size_t& chunk_bytes,
                    bool last) {
    if (level == igzip_level) {
      deflate_with_igzip(filtered, chunk, chunk_bytes, last);
    } else {
      deflate_with_zlib(filtered, chunk, chunk_bytes, last);
    }
  }

  void deflate_with_igzip(std::span<unsigned char> filtered, memory::GrowingBytes& chunk,
                          std::size_t& chunk_bytes, bool last) {
    // A fresh stream per strip: a piece must not refer back into another.
    isal_deflate_init(&igzip);
    igzip.level = igzip_engine_level;
    igzip.level_buf = igzip_buffer.get();
    igzip.level_buf_size = ISAL_DEF_LVL1_DEFAULT;
    igzip.flush = last ? NO_FLUSH : SYNC_FLUSH;
    igzip.end_of_stream = last ? 1 : 0;
    igzip.next_in = filtered.data();
    igzip.avail_in = static_cast<std::uint32_t>(filtered.size());
    // igzip has no bound function; incompressible strips come out as stored
    // blocks (5 bytes per 64 KiB), and a full buffer only means another call.
    const std::size_t first_guess = chunk_bytes + filtered.size() + filtered.size() / 64 + 1024 + 4;
    chunk.grow_to(first_guess);
    for (;;) {
      igzip.next_out = chunk.data() + chunk_bytes;
      igzip.avail_out = static_cast<std::uint32_t>(chunk.size() - chunk_bytes - 4);
      if (isal_deflate(&igzip) != COMP_OK) throw std::runtime_error("igzip could not compress a PNG strip");
      chunk_bytes = static_cast<std::size_t>(igzip.next_out - chunk.data());
      const bool complete = last ? igzip.internal_state.state == ZSTATE_END
                                 : igzip.avail_in == 0 && igzip.internal_state.state == ZSTATE_NEW_HDR;
      if (complete) return;
      if (igzip.avail_out > 0) throw std::runtime_error("igzip stopped before the end of a PNG strip");
      chunk.grow_to(chunk.size() * 2);
    }
  }

  void deflate_with_zlib(std::span<unsigned char> filtered, memory::GrowingBytes& chunk,
                         std::size_t& chunk_bytes, bool last) {
    deflateReset(&stream);
    // deflateBound covers a finished stream; a sync flush adds at most an
    // empty stored block (5 bytes) and the bits pending before it.
    const std::size_t needed = chunk_bytes + deflateBound(&stream, static_cast<uLong>(filtered.size())) + 16 + 4;
    chunk.grow_to(needed);
    stream.next_in = filtered.data();
    stream.avail_in = static_cast<uInt>(filtered.size());
    stream.next_out = chunk.data() + chunk_bytes;
    stream.avail_out = static_cast<uInt>(chunk.size() - chunk_bytes - 4);  // room for the CRC
    const int status = deflate(&stream, last ? Z_FINISH : Z_SYNC_FLUSH);
    const bool complete = last ? status == Z_STREAM_END : status == Z_OK && stream.avail_in == 0 && stream.avail_out > 0;
    if (!complete) throw std::runtime_error("zlib could not compress a PNG strip");
    chunk_bytes = static_cast<std::size_t>(stream.next_out - chunk.data());
  }
};

void ImageDataEncoder::CompressorDeleter::operator()(Compressor* compressor) const { delete compressor; }

std::size_t ImageDataEncoder::strip_rows(std::size_t row_bytes) {
  return std::max<std::size_t>(1, strip_target_bytes / (row_bytes + 1));
}

ImageDataEncoder::ImageDataEncoder(ByteSink& sink, std::int64_t width, std::int64_t height, int bytes_per_sample,
                                   int level)
    : sink_(sink),
      row_bytes_(static_cast<std::size_t>(width) * 3 * static_cast<std::size_t>(bytes_per_sample)),
      bytes_per_pixel_(3 * static_cast<std::size_t>(bytes_per_sample)),
      swap_bytes_(bytes_per_sample == 2 && std::endian::native == std::endian::little),
      level_(level),
      height_(height),
      rows_per_strip_(strip_rows(row_bytes_)) {
  // Only memory depends on the thread count: two strips per thread keep
  // every thread busy when strips compress at different speeds. One
  // usable thread has no other to compress a batch beside the next.
  std::size_t strips_per_batch = 2 * static_cast<std::size_t>(parallel::thread_count());
  overlapped_ = parallel::usable_threads() > 1;
  if (row_bytes_ > strip_target_bytes) {
    strips_per_batch = std::clamp<std::size_t>(wide_batch_bytes / row_bytes_, 1, strips_per_batch);
    overlapped_ = false;
  }
  batch_rows_ = std::min(strips_per_batch * rows_per_strip_, static_cast<std::size_t>(height_));
  // The second batch is made when the first is full: a picture of one
  // batch has no second.
  batches_[0].rows.reset(batch_rows_ * (row_bytes_ + 1));
  for (Batch& batch : batches_) batch.strips.resize(strips_per_batch);
}

std::unique_ptr<ImageDataEncoder::Compressor, ImageDataEncoder::CompressorDeleter> ImageDataEncoder::take_compressor() {
  {
    std::lock_guard lock(free_compressors_mutex_);
    if (!free_compressors_.empty()) {
      auto compressor = std::move(free_compressors_.back());
      free_compressors_.pop_back();
      return compressor;
    }
  }
  return std::unique_ptr<Compressor, CompressorDeleter>(new Compressor(level_));
}

void ImageDataEncoder::give_back(std::unique_ptr<Compressor, CompressorDeleter> compressor) {
  std::lock_guard lock(free_compressors_mutex_);
  free_compressors_.push_back(std::move(compressor));
}

void ImageDataEncoder::add_rows(std::span<const std::byte> rows, std::size_t count) {
  if (rows.size() != count * row_bytes_) throw std::invalid_argument("PNG writer: rows must hold width * 3 samples");
  if (rows_added_ + static_cast<std::int64_t>(count) > height_)
    throw std::logic_error("PNG writer: more rows than the picture's height");
  const std::size_t slot_bytes = row_bytes_ + 1;
  for (; count > 0; --count) {
    Batch& batch = batches_[filling_];
    std::memcpy(batch.rows.data() + batch.row_count * slot_bytes + 1, rows.data(), row_bytes_);
    rows = rows.subspan(row_bytes_);
    ++batch.row_count;
    ++rows_added_;
    if (batch.row_count == batch_rows_) start_batch();
  }
}

void ImageDataEncoder::finish() {
  if (rows_added_ != height_) throw std::logic_error("PNG writer: finish() before the last row");
  if (batches_[filling_].row_count > 0) start_batch();
  write_compressed_batch();
  write_trailer_chunk();
}

// The filling batch is compressed on the pool, after the one before it is
// written; the rows go on into the other batch meanwhile. Compressed in
// step with the rest of the work, a batch's last strips left the other
// threads waiting (bands and batches do not line up). The last batch, and
// batches that do not overlap, compress here: nothing would run beside
// them, and a picture of one small batch then wakes no pool thread.
void ImageDataEncoder::start_batch() {
  write_compressed_batch();
  Batch& batch = batches_[filling_];
  batch.first_strip = strips_started_;
  batch.holds_last_row = rows_added_ == height_;
  batch.strip_count = (batch.row_count + rows_per_strip_ - 1) / rows_per_strip_;
  strips_started_ += batch.strip_count;
  if (!overlapped_ || batch.holds_last_row) {
    compress_batch(batch);
    write_batch(batch);
    batch.row_count = 0;
    return;
  }
  compressing_batch_ = filling_;
  compressing_.start([this, &batch] { compress_batch(batch); });
  filling_ = 1 - filling_;
  Batch& next = batches_[filling_];
  next.row_count = 0;
  next.rows.reset(batch_rows_ * (row_bytes_ + 1));
}

void ImageDataEncoder::compress_batch(Batch& batch) {
  parallel::for_each_index(static_cast<std::int64_t>(batch.strip_count), [&](std::int64_t index, int) {
    auto compressor = take_compressor();
    compress_strip(batch, static_cast<std::size_t>(index), *compressor);
    give_back(std::move(compressor));
  });
}

// Waits for the batch compressing, if any, and writes it.
void ImageDataEncoder::write_compressed_batch() {
  if (!compressing_.running()) return;
  compressing_.wait();
  write_batch(batches_[compressing_batch_]);
}

// The batch's chunks, in order.
void ImageDataEncoder::write_batch(const Batch& batch) {
  for (std::size_t i = 0; i < batch.strip_count; ++i) {
    const Strip& strip = batch.strips[i];
    sink_.write(strip.chunk.data(), strip.chunk_bytes);
    adler_ = static_cast<std::uint32_t>(
        adler32_combine(adler_, strip.adler, static_cast<z_off_t>(strip.filtered_bytes)));
  }
}

void ImageDataEncoder::compress_strip(Batch& batch, std::size_t index, Compressor& compressor) {
  Strip& strip = batch.strips[index];
  const bool last = batch.holds_last_row && index + 1 == batch.strip_count;
  const std::size_t first_row = index * rows_per_strip_;
  const std::size_t rows = std::min(rows_per_strip_, batch.row_count - first_row);
  // The pending rows are laid out as the filtered stream is (a type byte
  // before each row), so each strip is filtered where it lies: no second
  // copy of the rows, which for a very wide row is megabytes.
  const std::size_t slot_bytes = row_bytes_ + 1;
  auto* strip_start = reinterpret_cast<unsigned char*>(batch.rows.data()) + first_row * slot_bytes;
  for (std::size_t r = 0; r < rows; ++r)
    filter_row(strip_start + r * slot_bytes, row_bytes_, bytes_per_pixel_, swap_bytes_);
  const std::span<unsigned char> filtered(strip_start, rows * slot_bytes);
  strip.filtered_bytes = filtered.size();
  strip.adler = isal_adler32(1, filtered.data(), filtered.size());

  // Chunk: 4 length bytes, the type, [zlib header,] the deflate piece, CRC.
  memory::GrowingBytes& chunk = strip.chunk;
  chunk.grow_to(16);
  std::memcpy(chunk.data() + 4, idat_type.data(), idat_type.size());
  strip.chunk_bytes = 8;
  if (batch.first_strip + index == 0) {
    const auto header = zlib_header(level_);
    std::memcpy(chunk.data() + 8, header.data(), header.size());
    strip.chunk_bytes += header.size();
  }
  compressor.deflate_into(filtered, chunk, strip.chunk_bytes, last);
  const std::size_t data_bytes = strip.chunk_bytes - 8;
  put_u32(chunk.data(), static_cast<std::uint32_t>(data_bytes));
  put_u32(chunk.data() + strip.chunk_bytes, crc32_gzip_refl(0, chunk.data() + 4, data_bytes + 4));
  strip.chunk_bytes += 4;
}

void ImageDataEncoder::write_trailer_chunk() {
  std::array<unsigned char, 16> chunk{};
  put_u32(chunk.data(), 4);
  std::memcpy(chunk.data() + 4, idat_type.data(), idat_type.size());
  put_u32(chunk.data() + 8, adler_);
  put_u32(chunk.data() + 12, crc32_gzip_refl(0, chunk.data() + 4, 8));
  sink_.write(chunk.data(), chunk.size());
}

}  // namespace wardtone::png::detail
