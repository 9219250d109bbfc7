// SPDX-License-Identifier: MIT
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputPart.h>
#include <OpenEXR/ImfMultiPartInputFile.h>
#include <OpenEXR/ImfRgba.h>
#include <OpenEXR/ImfRgbaFile.h>
#include <OpenEXR/ImfStandardAttributes.h>
#include <OpenEXR/ImfStringAttribute.h>
#include <Imath/half.h>
#include <OpenEXR/ImfThreading.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "formats/openexr/exr_detail.hpp"
#include "formats/openexr/exr_half.hpp"
#include "formats/row_band.hpp"
#include "memory/page_buffer.hpp"
#include "parallel/parallel_for.hpp"
#include "wardtone/core/errors.hpp"
#include "wardtone/formats/openexr.hpp"

namespace wardtone::openexr {
namespace {

using detail::ChannelChoice;
using detail::ColourMode;

// The library's own guard against huge tiles; process-wide, so set once.
// Its image-size twin (Header::setMaxImageSize) is left alone: it would
// also bind the writer, and it compares in int, where the 2^31-a-side limit
// of the header checks cannot be expressed. Those checks run before the
// library sees the file at all.
void install_library_limits() {
  static std::once_flag once;
  std::call_once(once, [] { Imf::Header::setMaxTileSize(detail::max_tile_side, detail::max_tile_side); });
}

// OpenEXR decodes the chunks of one readPixels call on its own thread pool
// (process-wide): as many threads as the conversion has, none for one, so
// that --threads 1 decodes on the calling thread alone. The values are the
// same whatever the count. Set only by readers that use it: a picture kept
// whole is read in pieces on the conversion's threads instead.
void match_library_threads(int threads) {
  static std::mutex mutex;
  const std::scoped_lock lock(mutex);
  const int wanted = threads > 1 ? threads : 0;
  if (Imf::globalThreadCount() != wanted) Imf::setGlobalThreadCount(wanted);
}

// A file whose header is not the one read first, which the reader's bands
// and frame buffers were laid out for.
CorruptInput changed_header(const std::string& name) {
  return CorruptInput(name, "the file changed while it was read: its header is not the one read first");
}

// Fewer pixels than this in a band convert on one thread.
constexpr std::int64_t min_parallel_pixels = std::int64_t{1} << 15;

struct Window {
  std::int64_t x0 = 0, y0 = 0, x1 = -1, y1 = -1;  // inclusive
  std::int64_t width() const { return x1 - x0 + 1; }
  std::int64_t height() const { return y1 - y0 + 1; }
  bool empty() const { return x1 < x0 || y1 < y0; }
};

Window window_of(const Imath::Box2i& box) { return {box.min.x, box.min.y, box.max.x, box.max.y}; }

std::string describe(const Window& w) { return detail::describe_box(w.x0, w.y0, w.x1, w.y1); }

// Decodes the data window in bands of whole rows (its full width) and hands
// out display rows from them, black outside the data window. A band is read
// with one readPixels call through a frame buffer whose origin is the band's
// first row, so nothing larger than a band is ever allocated here.
class ExrReader final : public ImageReader {
 public:
  ExrReader(InputFile input, const ReaderSettings& settings, std::size_t band_bytes);
  ExrReader(const ExrReader&) = delete;
  ExrReader& operator=(const ExrReader&) = delete;

  const ImageInfo& info() const override { return info_; }
  void read_row(std::span<float> row) override;
  void read_rows(std::span<float> rows) override;
  void restart() override { next_row_ = 0; }  // a band holding the top rows stays valid

 private:
  void open(const ReaderSettings& settings, std::size_t band_bytes);
  void describe_units(const Imf::Header& header);
  void fill_band(std::int64_t y);
  bool has_data(std::int64_t y) const;  // file row y lies in the display and data windows
  bool band_holds(std::int64_t y) const;
  // Display row at file row y from the band, which holds it if it has data.
  void convert_row(std::int64_t y, std::span<float> row) const;
  template <typename Sample>
  void read_band(std::int64_t first, std::int64_t last, std::span<Sample> band);
  void read_in_pieces(const Imf::FrameBuffer& frame, std::int64_t first, std::int64_t last);
  void read_piece(const Imf::FrameBuffer& frame, std::int64_t first, std::int64_t last);
  // The part's data window and channels are those open() read and checked.
  bool laid_out_as_read(const Imf::Header& header) const;
  template <typename Sample>
  void copy_channels(const Sample* in, std::size_t count, float* out) const;

  InputFile input_;
  detail::InputStream stream_;
  std::unique_ptr<Imf::MultiPartInputFile> file_;
  std::unique_ptr<Imf::InputPart> part_;
  std::unique_ptr<Imf::RgbaInputFile> rgba_file_;  // luminance/chroma pictures

  ImageInfo info_;
  int part_index_ = 0;
  ChannelChoice choice_;
  Window data_, display_, overlap_;

  // Rows of the data window, by file y: floats, or halves for a data window
  // of HALF channels kept whole; luminance/chroma pictures use rgba_band_.
  // PageBuffers, never zero-filled: OpenEXR writes every sample but those of
  // a missing channel, which read_band zeroes itself. A sequence frame's
  // band zeroed by std::vector and faulted in 4 KiB at a time took a sixth
  // of the sequence's CPU time (perf). RgbaInputFile writes all of an Rgba.
  formats::RowBand<memory::PageBuffer<float>> band_;  // 3 floats a pixel
  formats::RowBand<memory::PageBuffer<Imath::half>> half_band_;  // 3 halves a pixel
  formats::RowBand<std::vector<Imf::Rgba>> rgba_band_;
  bool halves_ = false;  // half_band_ in use
  bool kept_whole_ = false;  // the band is the whole data window
  // Rows a chunk holds, for a picture kept whole that is read in pieces on
  // every thread (read_in_pieces); 0 where OpenEXR's own threads decode.
  std::int64_t piece_chunk_lines_ = 0;
  bool decreasing_ = false;  // the part's chunks lie bottom row first
  Imath::Box2i read_window_;
  Imf::ChannelList read_channels_;
  std::int64_t next_row_ = 0;
};

ExrReader::ExrReader(InputFile input, const ReaderSettings& settings, std::size_t band_bytes)
    : input_(std::move(input)), stream_(input_) {
  std::uint8_t magic[4] = {};
  input_.seek(0);
  const std::size_t got = input_.read(magic, sizeof magic);
  if (!looks_like(std::span<const std::uint8_t>(magic, got)))
    throw CorruptInput(input_.name(), "not an OpenEXR file: it does not start with the magic number 76 2f 31 01");
  try {
    open(settings, band_bytes);
  } catch (...) {
    detail::rethrow_translated(input_.name(), "OpenEXR header", stream_.take_failure(), detail::Direction::reading);
  }

  install_library_limits();
  if (piece_chunk_lines_ == 0) match_library_threads(parallel::usable_threads());
  try {
    stream_.seekg(0);
    if (choice_.mode == ColourMode::luminance_chroma) {
      rgba_file_ = choice_.layer.empty() ? std::make_unique<Imf::RgbaInputFile>(stream_)
                                         : std::make_unique<Imf::RgbaInputFile>(stream_, choice_.layer);
    } else {
      // Read in pieces, this file's line buffers are never used.
      file_ = std::make_unique<Imf::MultiPartInputFile>(stream_, piece_chunk_lines_ > 0 ? 0 : Imf::globalThreadCount());
      part_ = std::make_unique<Imf::InputPart>(*file_, part_index_);
      // The bands are laid out for the header open() read (an input in
      // memory may change under the reader).
      if (!laid_out_as_read(part_->header()))
        throw changed_header(input_.name());
    }
  } catch (...) {
    detail::rethrow_translated(input_.name(), "OpenEXR", stream_.take_failure(), detail::Direction::reading);
  }
}

void ExrReader::open(const ReaderSettings& settings, std::size_t band_bytes) {
  const std::string& name = input_.name();
  const detail::FileHeaders headers = detail::read_headers(stream_, name);
  const int part = detail::choose_part(headers, settings.part, name, settings.layer);
  detail::check_limits(headers, part, input_.size(), name);
  const Imf::Header& header = headers.parts[static_cast<std::size_t>(part)];
  const detail::PartKind kind = detail::part_kind(header, headers.version);

  choice_ = *detail::choose_channels(header, settings.layer);
  if (choice_.mode == ColourMode::luminance_chroma && part != 0)
    throw Unsupported(name, "luminance/chroma (Y, RY, BY) channels are read only from the first part of a file");
  for (const std::string& channel : choice_.names) {
    if (channel.empty()) continue;
    const Imf::Channel* c = header.channels().findChannel(channel);
    if (c->xSampling != 1 || c->ySampling != 1)
      throw Unsupported(name, "channel " + channel + " is subsampled (" + std::to_string(c->xSampling) + " x " +
                                  std::to_string(c->ySampling) + "), which only chroma channels may be");
  }

  data_ = window_of(header.dataWindow());
  display_ = window_of(header.displayWindow());
  overlap_ = {std::max(data_.x0, display_.x0), std::max(data_.y0, display_.y0), std::min(data_.x1, display_.x1),
              std::min(data_.y1, display_.y1)};

  info_.width = display_.width();
  info_.height = display_.height();
  info_.format = "openexr";
  info_.layout = detail::describe_layout(headers, part, choice_);
  if (overlap_.empty()) {
    info_.data_window = Region{0, 0, 0, 0};
    info_.warnings.push_back("the data window " + describe(data_) + " lies outside the display window " +
                             describe(display_) + "; the picture is black");
  } else {
    info_.data_window =
        Region{overlap_.x0 - display_.x0, overlap_.y0 - display_.y0, overlap_.width(), overlap_.height()};
  }
  describe_units(header);
  if (const auto* software = header.findTypedAttribute<Imf::StringAttribute>("software"))
    info_.software = software->value();
  if (Imf::hasFramesPerSecond(header)) {
    const Imf::Rational rate = Imf::framesPerSecond(header);
    const double fps = rate.d == 0 ? 0.0 : static_cast<double>(rate.n) / rate.d;
    if (std::isfinite(fps) && fps > 0.0)
      info_.frames_per_second = fps;
    else
      info_.warnings.push_back(
          fmt::format("framesPerSecond {}/{} is not a positive rate; it is ignored", rate.n, rate.d));
  }
  // pixel_aspect stays 1: the field mirrors Radiance's PIXASPECT (pixel
  // height / width); OpenEXR's pixelAspectRatio is width / height.
  for (const std::string& warning : choice_.warnings) info_.warnings.push_back(warning);

  const bool rgba = choice_.mode == ColourMode::luminance_chroma;
  const auto width = static_cast<std::size_t>(data_.width());
  part_index_ = part;
  read_window_ = header.dataWindow();
  read_channels_ = header.channels();
  decreasing_ = header.lineOrder() == Imf::DECREASING_Y;
  // Within the budget the whole data window is one band: the first pass
  // decodes it, a piece of whole chunks on each thread (scanline parts) or
  // in one readPixels call on OpenEXR's threads (tiles, luminance/chroma),
  // and the later passes find it decoded. HALF channels stay halves there (half
  // the memory; OpenEXR's conversion to float and read_row's are both exact).
  bool all_half = !rgba;
  for (const std::string& channel : choice_.names)
    if (!channel.empty() && header.channels().findChannel(channel)->type != Imf::HALF) all_half = false;
  const std::size_t kept_pixel_bytes = rgba ? sizeof(Imf::Rgba) : 3 * (all_half ? sizeof(Imath::half) : sizeof(float));
  const auto height = static_cast<std::size_t>(std::max<std::int64_t>(data_.height(), 0));
  if (!overlap_.empty() && height <= settings.memory_budget / (width * kept_pixel_bytes)) {
    halves_ = all_half;
    kept_whole_ = true;
    if (!rgba && kind == detail::PartKind::scanline && parallel::usable_threads() > 1)
      piece_chunk_lines_ = detail::chunk_lines(header, kind);
    if (rgba)
      rgba_band_ = {data_.height(), data_.height(), width};
    else if (halves_)
      half_band_ = {data_.height(), data_.height(), 3 * width};
    else
      band_ = {data_.height(), data_.height(), 3 * width};
    return;
  }
  // Not RowBand::for_bytes: the band is whole chunks, at least band_rows and
  // a chunk per thread (one readPixels call shares its chunks over
  // OpenEXR's threads), smaller only where band_bytes holds less, never as
  // large as band_bytes allows.
  const std::size_t row_bytes = width * (rgba ? sizeof(Imf::Rgba) : 3 * sizeof(float));
  const std::int64_t lines = detail::chunk_lines(header, kind);
  const std::int64_t affordable = static_cast<std::int64_t>(band_bytes / row_bytes);
  const std::int64_t wanted = std::max(detail::band_rows, lines * std::max(parallel::usable_threads(), 1));
  std::int64_t rows = (wanted + lines - 1) / lines * lines;
  if (rows > affordable) rows = affordable >= lines ? affordable - affordable % lines : affordable;
  if (rgba)
    rgba_band_ = {rows, data_.height(), width};
  else
    band_ = {rows, data_.height(), 3 * width};
}

void ExrReader::describe_units(const Imf::Header& header) {
  info_.primaries = detail::to_primaries(header);
  if (!rgb_to_xyz(info_.primaries)) {
    info_.warnings.push_back("the chromaticities attribute defines no usable RGB primaries; Rec.709/sRGB assumed");
    info_.primaries = srgb_primaries;
  }
  info_.absolute = false;
  info_.to_absolute = {1.0, 1.0, 1.0};
  if (Imf::hasWhiteLuminance(header)) {
    const double white = detail::decimal_value(Imf::whiteLuminance(header));
    if (std::isfinite(white) && white > 0.0) {
      info_.absolute = true;
      info_.to_absolute = {white, white, white};
    } else {
      info_.warnings.push_back("whiteLuminance " + std::to_string(white) +
                               " is not a positive number of cd/m²; the values are taken as relative");
    }
  }
}

void ExrReader::read_row(std::span<float> row) {
  if (row.size() != static_cast<std::size_t>(info_.width) * 3)
    throw std::invalid_argument("read_row: the row needs width * 3 floats");
  if (next_row_ >= info_.height) throw std::logic_error("read_row: past the last row of " + input_.name());
  const std::int64_t y = display_.y0 + next_row_;
  if (has_data(y) && !band_holds(y)) fill_band(y);
  convert_row(y, row);
  ++next_row_;
}

// A picture kept whole is decoded by the first row's call; its rows then
// convert to floats on every thread. Bands that may need decoding midway
// go row by row.
void ExrReader::read_rows(std::span<float> rows) {
  const auto row_floats = static_cast<std::size_t>(info_.width) * 3;
  if (!kept_whole_ || rows.size() % row_floats != 0) return ImageReader::read_rows(rows);
  const auto count = static_cast<std::int64_t>(rows.size() / row_floats);
  if (next_row_ + count > info_.height) throw std::logic_error("read_rows: past the last row of " + input_.name());
  if (!overlap_.empty() && !band_holds(overlap_.y0)) fill_band(overlap_.y0);
  parallel::for_each_index(
      count,
      [&](std::int64_t r, int) {
        convert_row(display_.y0 + next_row_ + r, rows.subspan(static_cast<std::size_t>(r) * row_floats, row_floats));
      },
      std::max<std::int64_t>(2, min_parallel_pixels / info_.width));
  next_row_ += count;
}

bool ExrReader::has_data(std::int64_t y) const { return !overlap_.empty() && y >= overlap_.y0 && y <= overlap_.y1; }

bool ExrReader::band_holds(std::int64_t y) const {
  if (choice_.mode == ColourMode::luminance_chroma) return rgba_band_.holds(y);
  return halves_ ? half_band_.holds(y) : band_.holds(y);
}

void ExrReader::convert_row(std::int64_t y, std::span<float> row) const {
  if (!has_data(y)) return std::fill(row.begin(), row.end(), 0.0f);
  const auto first = static_cast<std::size_t>(overlap_.x0 - data_.x0);
  const auto count = static_cast<std::size_t>(overlap_.width());
  // Black only outside the data window: the data's samples are all written
  // below, and a fill of the whole row cost 3 % of a sequence's CPU time.
  const auto left = 3 * static_cast<std::size_t>(overlap_.x0 - display_.x0);
  std::fill(row.begin(), row.begin() + static_cast<std::ptrdiff_t>(left), 0.0f);
  std::fill(row.begin() + static_cast<std::ptrdiff_t>(left + 3 * count), row.end(), 0.0f);
  float* out = row.data() + left;
  if (choice_.mode == ColourMode::luminance_chroma) {
    const Imf::Rgba* in = rgba_band_.row(y).data() + first;
    for (std::size_t i = 0; i < count; ++i) {
      out[3 * i] = in[i].r;
      out[3 * i + 1] = in[i].g;
      out[3 * i + 2] = in[i].b;
    }
  } else if (halves_) {
    copy_channels(half_band_.row(y).data() + 3 * first, count, out);
  } else {
    copy_channels(band_.row(y).data() + 3 * first, count, out);
  }
}

template <typename Sample>
void ExrReader::copy_channels(const Sample* in, std::size_t count, float* out) const {
  if (choice_.mode == ColourMode::luminance) {
    for (std::size_t i = 0; i < count; ++i) out[3 * i] = out[3 * i + 1] = out[3 * i + 2] = in[3 * i];
  } else if constexpr (std::is_same_v<Sample, Imath::half>) {
    static_assert(sizeof(Imath::half) == sizeof(std::uint16_t));
    halves_to_floats(reinterpret_cast<const std::uint16_t*>(in), out, 3 * count);
  } else {
    std::copy_n(in, 3 * count, out);
  }
}

template <typename Sample>
void ExrReader::read_band(std::int64_t first, std::int64_t last, std::span<Sample> band) {
  const std::int64_t rows = last - first + 1;
  const std::int64_t width = data_.width();
  Imf::FrameBuffer frame;
  const Imath::V2i origin(static_cast<int>(data_.x0), static_cast<int>(first));
  const Imf::PixelType type = std::is_same_v<Sample, Imath::half> ? Imf::HALF : Imf::FLOAT;
  for (std::size_t c = 0; c < 3; ++c) {
    if (choice_.names[c].empty()) {
      // Read as 0 (a luminance picture's other two are never read).
      if (choice_.mode == ColourMode::rgb)
        for (std::size_t i = c; i < band.size(); i += 3) band[i] = Sample(0.0f);
      continue;
    }
    frame.insert(choice_.names[c], Imf::Slice::Make(type, band.data() + c, origin, std::int64_t{width},
                                                    std::int64_t{rows}, std::size_t{3 * sizeof(Sample)},
                                                    static_cast<std::size_t>(width) * 3 * sizeof(Sample)));
  }
  if (piece_chunk_lines_ > 0) return read_in_pieces(frame, first, last);
  part_->setFrameBuffer(frame);
  part_->readPixels(static_cast<int>(first), static_cast<int>(last));
}

// A picture kept whole, read as one piece of whole chunks a thread, each
// through a file of its own with one line buffer and no threads of its own.
// One readPixels call on OpenEXR's pool read every chunk on the calling
// thread, a third thread beside the pool's two on two cores, and filled
// four line buffers: a 1920 x 1080 HALF PIZ frame took 63.0 ms and 1900
// page faults, in pieces 54.7 ms and 1700 (hyperfine, 30 runs each).
void ExrReader::read_in_pieces(const Imf::FrameBuffer& frame, std::int64_t first, std::int64_t last) {
  const std::int64_t chunks = (last - first) / piece_chunk_lines_ + 1;
  const auto pieces = std::min<std::int64_t>(chunks, parallel::usable_threads());
  if (pieces == 1) {
    part_->setFrameBuffer(frame);
    part_->readPixels(static_cast<int>(first), static_cast<int>(last));
    return;
  }
  // Every piece's failure is kept, and the one of the piece read first in
  // the file's line order is thrown: that is the one a single readPixels
  // call, and --threads 1, report. The first to fail on the pool was a
  // matter of timing.
  std::vector<std::exception_ptr> failures(static_cast<std::size_t>(pieces));
  parallel::for_each_index(pieces, [&](std::int64_t piece, int) {
    try {
      read_piece(frame, first + chunks * piece / pieces * piece_chunk_lines_,
                 std::min(last, first + chunks * (piece + 1) / pieces * piece_chunk_lines_ - 1));
    } catch (...) {
      failures[static_cast<std::size_t>(piece)] = std::current_exception();
    }
  });
  for (std::int64_t i = 0; i < pieces; ++i)
    if (const std::exception_ptr& failure = failures[static_cast<std::size_t>(decreasing_ ? pieces - 1 - i : i)])
      std::rethrow_exception(failure);
}

void ExrReader::read_piece(const Imf::FrameBuffer& frame, std::int64_t first, std::int64_t last) {
  InputFile own = input_.duplicate();
  detail::InputStream stream(own);
  try {
    // Checked as the first reading was before OpenEXR sees it, and the same
    // layout as the one the frame buffer was made for: a file changed since
    // must neither make OpenEXR write outside it nor leave channels unwritten.
    const detail::FileHeaders headers = detail::read_headers(stream, input_.name());
    if (static_cast<std::size_t>(part_index_) >= headers.parts.size() ||
        !laid_out_as_read(headers.parts[static_cast<std::size_t>(part_index_)]))
      throw changed_header(input_.name());
    detail::check_limits(headers, part_index_, own.size(), input_.name());
    stream.seekg(0);
    Imf::MultiPartInputFile file(stream, 0);
    Imf::InputPart part(file, part_index_);
    if (!laid_out_as_read(part.header()))
      throw changed_header(input_.name());
    part.setFrameBuffer(frame);
    part.readPixels(static_cast<int>(first), static_cast<int>(last));
  } catch (...) {
    detail::rethrow_translated(input_.name(), "OpenEXR pixel data", stream.take_failure(), detail::Direction::reading);
  }
}

bool ExrReader::laid_out_as_read(const Imf::Header& header) const {
  return header.dataWindow() == read_window_ && header.channels() == read_channels_;
}

void ExrReader::fill_band(std::int64_t y) {
  const std::int64_t capacity =
      rgba_file_ ? rgba_band_.capacity() : (halves_ ? half_band_.capacity() : band_.capacity());
  const std::int64_t first = data_.y0 + (y - data_.y0) / capacity * capacity;
  const std::int64_t last = std::min(first + capacity - 1, data_.y1);
  const std::int64_t rows = last - first + 1;
  const std::int64_t width = data_.width();
  try {
    if (rgba_file_) {
      rgba_band_.fill(first, rows, [&](std::span<Imf::Rgba> band) {
        // Pixel (x, y) is at base + x + y * width; the base lies outside the
        // band, so it is formed as an integer, as Slice::Make does.
        const auto offset =
            static_cast<std::intptr_t>(data_.x0 + first * width) * static_cast<std::intptr_t>(sizeof(Imf::Rgba));
        auto* base = reinterpret_cast<Imf::Rgba*>(reinterpret_cast<std::intptr_t>(band.data()) - offset);
        rgba_file_->setFrameBuffer(base, 1, static_cast<std::size_t>(width));
        rgba_file_->readPixels(static_cast<int>(first), static_cast<int>(last));
      });
    } else if (halves_) {
      half_band_.fill(first, rows, [&](std::span<Imath::half> band) { read_band(first, last, band); });
    } else {
      band_.fill(first, rows, [&](std::span<float> band) { read_band(first, last, band); });
    }
  } catch (...) {
    detail::rethrow_translated(input_.name(), "OpenEXR pixel data", stream_.take_failure(), detail::Direction::reading);
  }
}

}  // namespace

#if WARDTONE_IN_MODULE
// The module's reader entry (openexr_loader.cpp finds it with dlsym): a C
// name, and none of the library's own, which the loader defines.
extern "C" ImageReader* wardtone_openexr_open_reader(InputFile& input, const ReaderSettings& settings,
                                                     std::size_t band_bytes) {
  return std::make_unique<ExrReader>(std::move(input), settings, std::max<std::size_t>(band_bytes, 1)).release();
}
#else
namespace detail {

std::unique_ptr<ImageReader> open_reader(InputFile input, const ReaderSettings& settings, std::size_t band_bytes) {
  return std::make_unique<ExrReader>(std::move(input), settings, std::max<std::size_t>(band_bytes, 1));
}

}  // namespace detail

std::unique_ptr<ImageReader> open_reader(InputFile input, const ReaderSettings& settings) {
  return detail::open_reader(std::move(input), settings, detail::default_band_bytes);
}
#endif

}  // namespace wardtone::openexr
