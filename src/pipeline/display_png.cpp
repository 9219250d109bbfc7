// SPDX-License-Identifier: MIT
#include "pipeline/display_png.hpp"

#include <fmt/format.h>

#include <span>
#include <stdexcept>

#include "wardtone/formats/png.hpp"

namespace wardtone {

DisplayPngRecorder::DisplayPngRecorder(ByteSink& output, std::int64_t width, std::int64_t height,
                                       const DisplayEncoding& encoding)
    : width_(width), height_(height), bits_(encoding.bits) {
  png::WriterSettings settings;
  settings.width = width;
  settings.height = height;
  settings.bits = encoding.bits;
  settings.transfer = encoding.transfer;
  writer_ = png::make_writer(output, settings);
  bytes_.resize(static_cast<std::size_t>(width) * 3);
}

DisplayPngRecorder::~DisplayPngRecorder() = default;

void DisplayPngRecorder::observe(const RenderedRow& row) {
  if (row.y != received_ || row.y >= height_ || row.codes.size() != static_cast<std::size_t>(width_) * 3)
    throw std::logic_error(fmt::format("DisplayPngRecorder: expected row {} of {} with {} codes, got row {} with {}",
                                       received_, height_, width_ * 3, row.y, row.codes.size()));
  ++received_;
  if (bits_ == 16) {
    writer_->write_row(std::as_bytes(row.codes));
    return;
  }
  for (std::size_t i = 0; i < bytes_.size(); ++i) bytes_[i] = static_cast<std::uint8_t>(row.codes[i]);
  writer_->write_row(std::as_bytes(std::span<const std::uint8_t>(bytes_)));
}

void DisplayPngRecorder::finish() {
  if (received_ != height_)
    throw std::logic_error(fmt::format("DisplayPngRecorder: finish() after {} of {} rows", received_, height_));
  writer_->finish();
}

}  // namespace wardtone
