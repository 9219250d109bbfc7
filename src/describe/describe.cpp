// SPDX-License-Identifier: MIT
#include "wardtone/describe.hpp"

#include <algorithm>
#include <memory>
#include <utility>

#include "wardtone/core/errors.hpp"
#include "wardtone/pipeline/tone_map.hpp"

namespace wardtone {

PictureDescription describe(InputFile input, const ReaderOptions& options) {
  PictureDescription description;
  description.input = input.name();
  try {
    const FormatRow* row = detect_input_format(input);
    if (row) description.format_title = std::string(row->read_description);
    std::unique_ptr<ImageReader> reader = open_image(std::move(input), options);
    // The statistics pass itself, so that `info` and a conversion can never
    // disagree on which pixels count or what their luminance is; the median
    // asks for its second pass. Ward's factor is defined at any adaptation,
    // a median of 0 too (a fisheye whose black border is over half the
    // frame), where the mean-value mapping refuses to divide; the scale
    // given as 1 spares a relative picture the advice to calibrate, since
    // its units are in the description.
    ToneMapSettings settings;
    settings.method = "ward";
    settings.scale = 1.0;
    settings.adaptation.kind = AdaptationKind::median;
    const Mapping mapping = analyse(*reader, settings);
    description.info = mapping.info;
    description.view = mapping.view;
    description.luminance = mapping.luminance;
    description.warnings = mapping.warnings;
  } catch (Error& error) {
    if (error.subject().empty()) error.set_subject(description.input);
    throw;
  }
  return description;
}

PictureDescription describe(const std::string& path, const ReaderOptions& options) {
  return describe(InputFile::open(path, std::min(spool_limit_for(options.max_pixels), default_spool_limit)), options);
}

}  // namespace wardtone
