// SPDX-License-Identifier: MIT
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "wardtone/convert.hpp"
#include "wardtone/io/output_file.hpp"
#include "pipeline/display_png.hpp"
#include "pipeline/false_color.hpp"
#include "pipeline/gamut_counter.hpp"
#include "pipeline/luminance_histogram.hpp"
#include "pipeline/thumbnails.hpp"
#include "pipeline/visibility.hpp"
#include "viewer/viewer_picture.hpp"

namespace wardtone::detail {

// The outputs beside the display image: visibility map, false colour and the
// HTML page. They ride along the rendering pass as row observers. The page
// embeds the other two, so while it is asked for their PNGs also go to
// memory (and only there when their files are not asked for).
class ExtraOutputs {
 public:
  // Opens every file, so that none appears unless all can be written.
  ExtraOutputs(const ConvertRequest& request, const Mapping& mapping);
  ExtraOutputs(const ExtraOutputs&) = delete;
  ExtraOutputs& operator=(const ExtraOutputs&) = delete;
  ~ExtraOutputs();

  std::vector<RowObserver*> observers();
  // After render(): writes the page, the last to be made.
  void finish();
  // Then renames every file into place.
  void commit();
  // Report keys of the visibility figures (when computed) and the gamut's.
  std::vector<std::pair<std::string, double>> report_fields() const;
  // With request.thumbnail_side, after render(): the reduced display image.
  std::string thumbnail_png() const;

 private:
  // One PNG that may go to its own file, to the page, or to both.
  struct Picture {
    std::unique_ptr<OutputFile> file;
    std::unique_ptr<MemorySink> memory;
    std::unique_ptr<ByteSink> both;
    ByteSink* sink = nullptr;
  };
  static Picture open_picture(const std::optional<std::string>& path, bool for_page);
  void write_page();

  const ConvertRequest& request_;
  const Mapping& mapping_;
  Picture visibility_png_, falsecolor_png_;
  std::unique_ptr<OutputFile> html_file_;
  std::unique_ptr<VisibilityAnalyser> visibility_;
  std::unique_ptr<FalseColorWriter> falsecolor_;
  std::unique_ptr<LuminanceHistogram> histogram_;
  std::unique_ptr<ThumbnailCollector> thumbnails_;
  // The page's display image at its real size.
  std::unique_ptr<MemorySink> display_memory_;
  std::unique_ptr<DisplayPngRecorder> display_png_;
  // The viewer page (--viewer): its picture rides along the pass.
  std::unique_ptr<OutputFile> viewer_file_;
  std::unique_ptr<ViewerPicture> viewer_picture_;
  std::unique_ptr<GamutCounter> gamut_;  // with a report or the page
  std::unique_ptr<ThumbnailCollector> frame_thumbnail_;  // with request.thumbnail_side
};

}  // namespace wardtone::detail
