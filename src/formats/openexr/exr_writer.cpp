// SPDX-License-Identifier: MIT
#include <Imath/half.h>
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfChromaticities.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfStandardAttributes.h>
#include <OpenEXR/ImfStringAttribute.h>

#include <algorithm>
#include <array>
#include <climits>
#include <cmath>
#include <cstring>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "formats/openexr/exr_detail.hpp"
#include "wardtone/core/errors.hpp"
#include "wardtone/formats/openexr.hpp"

namespace wardtone::openexr {
namespace {

// The library refuses window coordinates from INT_MAX / 2 on.
constexpr std::int64_t max_written_side = INT_MAX / 2;
constexpr float largest_half = 65504.0f;

// Attributes the writer sets itself or that OpenEXR reserves for its own
// structure; a string under one of these names would break the file.
const std::set<std::string>& reserved_names() {
  static const std::set<std::string> names{"channels",
                                           "compression",
                                           "dataWindow",
                                           "displayWindow",
                                           "lineOrder",
                                           "pixelAspectRatio",
                                           "screenWindowCenter",
                                           "screenWindowWidth",
                                           "chromaticities",
                                           "tiles",
                                           "type",
                                           "name",
                                           "version",
                                           "chunkCount",
                                           "view"};
  return names;
}

Imath::V2f chromaticity(Chromaticity c) { return Imath::V2f(static_cast<float>(c.x), static_cast<float>(c.y)); }

class ExrWriter final : public ImageWriter {
 public:
  ExrWriter(ByteSink& output, const WriterSettings& settings);
  ExrWriter(const ExrWriter&) = delete;
  ExrWriter& operator=(const ExrWriter&) = delete;

  SampleType sample_type() const override { return SampleType::float32; }
  void write_row(std::span<const std::byte> row) override;
  void finish() override;

 private:
  void require_usable(const char* operation) const;
  [[noreturn]] void fail();

  ByteSink& output_;
  std::int64_t width_ = 0;
  std::int64_t height_ = 0;
  detail::OutputStream stream_;
  std::vector<float> floats_;              // the caller's row, aligned
  std::vector<Imath::half> halves_;        // the row the library reads (R,G,B interleaved)
  std::unique_ptr<Imf::OutputFile> file_;  // after stream_: destroyed first, writing the offset table
  std::int64_t rows_written_ = 0;
  bool finished_ = false;
  bool failed_ = false;
};

ExrWriter::ExrWriter(ByteSink& output, const WriterSettings& settings)
    : output_(output), width_(settings.width), height_(settings.height), stream_(output) {
  // The offset table is written last, at the start of the file.
  if (!output_.seekable())
    throw std::invalid_argument("OpenEXR writer: " + output_.name() +
                                " is not seekable (the offset table is written last; open it with "
                                "OutputAccess::seekable)");
  if (width_ <= 0 || height_ <= 0) throw std::invalid_argument("OpenEXR writer needs a positive width and height");
  if (width_ > max_written_side || height_ > max_written_side)
    throw LimitExceeded(output_.name(),
                        "an OpenEXR picture is at most " + std::to_string(max_written_side) + " pixels wide and high");
  std::set<std::string> seen;
  for (const auto& [name, value] : settings.attributes) {
    if (name.empty() || name.find('\0') != std::string::npos)
      throw std::invalid_argument("not a valid OpenEXR attribute name: \"" + name + "\"");
    if (reserved_names().count(name) != 0)
      throw std::invalid_argument("the OpenEXR attribute \"" + name + "\" is the format's own, not free text");
    if (!seen.insert(name).second) throw std::invalid_argument("the OpenEXR attribute \"" + name + "\" is given twice");
  }

  Imf::Header header(static_cast<int>(width_), static_cast<int>(height_));
  header.compression() = Imf::ZIP_COMPRESSION;
  header.lineOrder() = Imf::INCREASING_Y;
  for (const char* channel : {"R", "G", "B"}) header.channels().insert(channel, Imf::Channel(Imf::HALF));
  Imf::addChromaticities(header,
                         Imf::Chromaticities(chromaticity(settings.primaries.red), chromaticity(settings.primaries.green),
                                             chromaticity(settings.primaries.blue), chromaticity(settings.primaries.white)));
  for (const auto& [name, value] : settings.attributes) header.insert(name, Imf::StringAttribute(value));

  const auto samples = static_cast<std::size_t>(width_) * 3;
  floats_.resize(samples);
  halves_.resize(samples);
  try {
    file_ = std::make_unique<Imf::OutputFile>(stream_, header);
    // yStride 0: every scanline is read from the same one-row buffer, so
    // rows go to the encoder as they come.
    Imf::FrameBuffer frame;
    const char* names[3] = {"R", "G", "B"};
    for (std::size_t c = 0; c < 3; ++c)
      frame.insert(names[c],
                   Imf::Slice(Imf::HALF, reinterpret_cast<char*>(halves_.data() + c), 3 * sizeof(Imath::half), 0));
    file_->setFrameBuffer(frame);
  } catch (...) {
    fail();
  }
}

void ExrWriter::fail() {
  failed_ = true;
  detail::rethrow_translated(output_.name(), "OpenEXR encoder", stream_.take_failure(), detail::Direction::writing);
}

void ExrWriter::require_usable(const char* operation) const {
  if (failed_) throw std::logic_error(std::string("OpenEXR writer: ") + operation + " after a failed write");
  if (finished_) throw std::logic_error(std::string("OpenEXR writer: ") + operation + " after finish()");
}

void ExrWriter::write_row(std::span<const std::byte> row) {
  require_usable("write_row");
  if (rows_written_ >= height_) throw std::logic_error("OpenEXR writer: more rows than the picture's height");
  if (row.size() != floats_.size() * sizeof(float))
    throw std::invalid_argument("OpenEXR writer: a row must hold width * 3 floats");
  std::memcpy(floats_.data(), row.data(), row.size());
  // A finite value stays finite: beyond the half range it becomes the
  // largest half rather than the infinity the plain conversion gives.
  for (std::size_t i = 0; i < floats_.size(); ++i) {
    float v = floats_[i];
    if (std::isfinite(v)) v = std::clamp(v, -largest_half, largest_half);
    halves_[i] = Imath::half(v);
  }
  try {
    file_->writePixels(1);
  } catch (...) {
    fail();
  }
  ++rows_written_;
}

void ExrWriter::finish() {
  require_usable("finish");
  if (rows_written_ != height_)
    throw std::logic_error("OpenEXR writer: finish() after " + std::to_string(rows_written_) + " of " +
                           std::to_string(height_) + " rows");
  // The destructor writes the offset table and swallows any error, which
  // the stream has kept.
  try {
    file_.reset();
  } catch (...) {
    fail();
  }
  if (std::exception_ptr failure = stream_.take_failure()) {
    failed_ = true;
    std::rethrow_exception(failure);
  }
  finished_ = true;
}

}  // namespace

#if WARDTONE_IN_MODULE
// The module's writer entry, found by openexr_loader.cpp.
extern "C" ImageWriter* wardtone_openexr_make_writer(ByteSink& output, const WriterSettings& settings) {
  return std::make_unique<ExrWriter>(output, settings).release();
}
#else
std::unique_ptr<ImageWriter> make_writer(ByteSink& output, const WriterSettings& settings) {
  return std::make_unique<ExrWriter>(output, settings);
}
#endif

}  // namespace wardtone::openexr
