// SPDX-License-Identifier: MIT
#include "wardtone/formats/reader_adjustments.hpp"

#include <fmt/format.h>

#include <sstream>
#include <string>
#include <vector>

#include "wardtone/core/errors.hpp"
#include "wardtone/core/view.hpp"

namespace wardtone {
namespace {

// The rows of the reader beneath, with what the user declared in its header.
class DeclaredReader final : public ImageReader {
 public:
  DeclaredReader(std::unique_ptr<ImageReader> input, ImageInfo info) : input_(std::move(input)), info_(std::move(info)) {}
  const ImageInfo& info() const override { return info_; }
  void read_row(std::span<float> row) override { input_->read_row(row); }
  void read_rows(std::span<float> rows) override { input_->read_rows(rows); }
  void restart() override { input_->restart(); }

 private:
  std::unique_ptr<ImageReader> input_;
  ImageInfo info_;
};

// parse_radiance_view tolerates what a file's header may hold; an option the
// user typed is refused instead, so that a typo never passes for a view.
void check_view(const std::string& options) {
  std::vector<std::string> problems;
  parse_radiance_view(options, radiance_default_view(), &problems);
  if (!problems.empty()) {
    // The reader's wording ("VIEW -vh abc: ...; ignored, ...") is about a
    // header it tolerates; a typed option is refused.
    std::string problem = problems.front();
    if (problem.rfind("VIEW ", 0) == 0) problem.erase(0, 5);
    problem = problem.substr(0, problem.find("; ignored"));
    throw InvalidSetting("--view", problem);
  }
  std::istringstream words(options);
  bool any = false;
  for (std::string word; words >> word; any = true) {
    if (word.rfind("-v", 0) == 0) continue;
    try {
      std::size_t used = 0;
      (void)std::stod(word, &used);
      if (used == word.size()) continue;
    } catch (const std::exception&) {
    }
    throw InvalidSetting("--view", fmt::format("'{}' is not a Radiance view option (-vta -vh 180 -vv 180, say)", word));
  }
  if (!any) throw InvalidSetting("--view", "is empty; give Radiance view options (-vta -vh 180 -vv 180, say)");
}

}  // namespace

std::unique_ptr<ImageReader> adjust_reader(std::unique_ptr<ImageReader> reader, const ReaderOptions& options) {
  if (options.view) check_view(*options.view);
  if (options.reduction.reduces()) {
    if (options.view) {
      // The declared view is the reduced picture's, so the file's own is
      // neither cropped nor refused.
      ImageInfo info = reader->info();
      info.view.clear();
      reader = std::make_unique<DeclaredReader>(std::move(reader), std::move(info));
    }
    reader = reduce(std::move(reader), options.reduction);
  }
  if (!options.view && !options.absolute) return reader;
  ImageInfo info = reader->info();
  if (options.view) info.view = *options.view;
  if (options.absolute) info.absolute = *options.absolute;
  return std::make_unique<DeclaredReader>(std::move(reader), std::move(info));
}

}  // namespace wardtone
