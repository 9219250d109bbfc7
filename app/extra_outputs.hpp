// SPDX-License-Identifier: MIT
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "command_line.hpp"
#include "wardtone/io/output_file.hpp"
#include "wardtone/pipeline/false_color.hpp"
#include "wardtone/pipeline/luminance_histogram.hpp"
#include "wardtone/pipeline/thumbnails.hpp"
#include "wardtone/pipeline/visibility.hpp"

namespace wardtone::app {

// The outputs beside the display image: visibility map, false colour and the
// HTML page. They ride along the rendering pass as row observers; the page
// embeds the other two, so when it is asked for alone they are written to a
// private temporary folder and read back.
class ExtraOutputs {
 public:
  ExtraOutputs(const Job& job, const Analysis& analysis);
  ExtraOutputs(const ExtraOutputs&) = delete;
  ExtraOutputs& operator=(const ExtraOutputs&) = delete;
  ~ExtraOutputs();

  std::vector<RowObserver*> observers();
  // After render(): completes every file (the page last).
  void commit(const Analysis& analysis, const std::string& report_parameters);
  // Report keys of the visibility figures (empty unless they were computed).
  std::vector<std::pair<std::string, double>> report_fields() const;

 private:
  std::string private_path(const std::string& name);

  const Job& job_;
  std::filesystem::path private_directory_;
  std::string visibility_path_, falsecolor_path_;
  std::unique_ptr<OutputFile> visibility_file_, falsecolor_file_, html_file_;
  std::unique_ptr<VisibilityAnalyser> visibility_;
  std::unique_ptr<FalseColorWriter> falsecolor_;
  std::unique_ptr<LuminanceHistogram> histogram_;
  std::unique_ptr<ThumbnailCollector> thumbnails_;
};

}  // namespace wardtone::app
