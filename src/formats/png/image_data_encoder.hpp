// SPDX-License-Identifier: MIT
// Internal to the PNG writer: the picture's IDAT chunks, compressed on every
// thread.
//
// Written here rather than through libpng because libpng compresses a
// picture as one zlib stream on one thread, and no library offers what pigz
// does for gzip: PNG's image data is a single zlib stream, but a deflate
// stream may be cut into pieces, each compressed on its own and ended with a
// sync flush (an empty stored block that aligns it to a byte), and the
// pieces concatenated; the zlib trailer's Adler-32 follows from the pieces'
// with zlib's adler32_combine. ISA-L's igzip (the default level) or zlib
// does all the compressing, ISA-L's SIMD code the checksums; this file only
// frames the chunks (length, type, data, CRC-32).
//
// The pieces are strips of rows of a size fixed by the row length alone,
// so the bytes written do not depend on the number of threads.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <span>
#include <vector>

#include "memory/growing_bytes.hpp"
#include "memory/page_buffer.hpp"
#include "parallel/background_task.hpp"
#include "wardtone/io/byte_sink.hpp"

namespace wardtone::png::detail {

class ImageDataEncoder {
 public:
  // bytes_per_sample: 1, or 2 for 16-bit rows in host order (written big-
  // endian); rows are RGB, so a pixel is 3 samples. level: 0..9, --png-level's.
  ImageDataEncoder(ByteSink& sink, std::int64_t width, std::int64_t height, int bytes_per_sample, int level);

  // `rows` holds `count` whole rows. Writes every complete batch of strips.
  void add_rows(std::span<const std::byte> rows, std::size_t count);
  // After the last row: the remaining strips and the zlib trailer.
  void finish();

  // Rows per strip for rows of `row_bytes` (the unfiltered row); public for tests.
  static std::size_t strip_rows(std::size_t row_bytes);
  // The widest row whose filtered bytes (1 GiB at most) one zlib call and
  // one IDAT chunk can hold.
  static std::int64_t max_row_pixels(int bytes_per_sample) {
    return ((std::int64_t{1} << 30) - 1) / (3 * bytes_per_sample);
  }

 private:
  struct Strip {
    memory::GrowingBytes chunk;   // a whole IDAT chunk: length, type, data, CRC
    std::size_t chunk_bytes = 0;  // used of `chunk`
    std::uint32_t adler = 1;      // of the strip's filtered bytes
    std::size_t filtered_bytes = 0;
  };
  // Reused from strip to strip (a fresh deflate state costs allocations and
  // page faults that showed in profiles), each by one strip at a time: taken
  // from a free list, not by thread number, so that no two strips can ever
  // share one's hash tables, whatever numbers the threads get.
  struct Compressor;
  struct CompressorDeleter {
    void operator()(Compressor* compressor) const;
  };

  // Rows as the filtered stream lays them out (a byte for the filter type
  // before each row), raw as added, filtered in place when compressed; and
  // the batch's strips compressed.
  struct Batch {
    memory::PageBuffer<std::byte> rows;
    std::size_t row_count = 0;
    std::size_t first_strip = 0;  // the picture's number of strips[0]
    bool holds_last_row = false;
    std::vector<Strip> strips;
    std::size_t strip_count = 0;
  };

  void start_batch();
  void compress_batch(Batch& batch);
  void write_compressed_batch();
  void write_batch(const Batch& batch);
  void compress_strip(Batch& batch, std::size_t index, Compressor& compressor);
  void write_trailer_chunk();

  ByteSink& sink_;
  std::size_t row_bytes_;
  std::size_t bytes_per_pixel_;
  bool swap_bytes_;
  int level_;
  std::int64_t height_;
  std::size_t rows_per_strip_;
  std::size_t batch_rows_ = 0;
  // Whether a batch compresses while the next fills: not on one thread, nor
  // for batches of very wide rows, whose second batch would double the
  // writer's memory.
  bool overlapped_ = true;

  // One batch takes rows while the other compresses.
  std::array<Batch, 2> batches_;
  std::size_t filling_ = 0;
  std::size_t compressing_batch_ = 0;
  std::int64_t rows_added_ = 0;
  std::size_t strips_started_ = 0;
  std::uint32_t adler_ = 1;  // of every filtered byte written so far
  std::unique_ptr<Compressor, CompressorDeleter> take_compressor();
  void give_back(std::unique_ptr<Compressor, CompressorDeleter> compressor);

  std::mutex free_compressors_mutex_;
  std::vector<std::unique_ptr<Compressor, CompressorDeleter>> free_compressors_;  // made on first use
  // The batch not filling, while it compresses. Last, so that it is waited
  // for before the members it uses are destroyed.
  parallel::BackgroundTask compressing_;
};

}  // namespace wardtone::png::detail
