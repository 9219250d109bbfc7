// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "wardtone/core/display.hpp"
#include "wardtone/formats/image.hpp"
#include "wardtone/io/byte_sink.hpp"
#include "wardtone/pipeline/row_observer.hpp"

namespace wardtone {

// The display image at its real size as a PNG, from the codes of the
// rendering pass, whatever format the main output is: the report page
// embeds it (the thumbnails stay for the strip of other adaptation
// choices). Rows stream into the PNG encoder, so only the compressed bytes
// are held, in `output`. finish() completes the PNG. Throws what
// png::make_writer throws, std::logic_error for rows out of order or of the
// wrong width.
class DisplayPngRecorder final : public RowObserver {
 public:
  DisplayPngRecorder(ByteSink& output, std::int64_t width, std::int64_t height, const DisplayEncoding& encoding);
  ~DisplayPngRecorder() override;
  void observe(const RenderedRow& row) override;
  void finish() override;

 private:
  std::int64_t width_, height_;
  int bits_;
  std::int64_t received_ = 0;
  std::unique_ptr<ImageWriter> writer_;
  std::vector<std::uint8_t> bytes_;  // an 8-bit row
};

}  // namespace wardtone
