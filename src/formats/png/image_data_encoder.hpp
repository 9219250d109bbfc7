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

#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <span>
#include <vector>

#include "memory/growing_bytes.hpp"
#include "memory/page_buffer.hpp"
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
    std::uint32_t adler = 1;           // of the strip's filtered bytes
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

  void compress_pending();
  void compress_strip(std::size_t strip_index, bool last, Strip& strip, Compressor& compressor);
  void write_trailer_chunk();

  ByteSink& sink_;
  std::size_t row_bytes_;
  std::size_t bytes_per_pixel_;
  bool swap_bytes_;
  int level_;
  std::int64_t height_;
  std::size_t rows_per_strip_;
  std::size_t strips_per_batch_;

  // The rows of the strips not yet compressed, each after a byte for its
  // filter type: raw as added, filtered in place when compressed.
  memory::PageBuffer<std::byte> pending_;
  std::size_t pending_rows_ = 0;
  std::int64_t rows_added_ = 0;
  std::size_t strips_done_ = 0;
  std::uint32_t adler_ = 1;          // of every filtered byte compressed so far
  std::vector<Strip> strips_;
  std::unique_ptr<Compressor, CompressorDeleter> take_compressor();
  void give_back(std::unique_ptr<Compressor, CompressorDeleter> compressor);

  std::mutex free_compressors_mutex_;
  std::vector<std::unique_ptr<Compressor, CompressorDeleter>> free_compressors_;  // made on first use
};

}  // namespace wardtone::png::detail
