// SPDX-License-Identifier: MIT
#include "extra_outputs.hpp"

#include <fmt/format.h>
#include <stdlib.h>

#include <fstream>
#include <sstream>

#include "wardtone/core/errors.hpp"
#include "wardtone/core/ward.hpp"
#include "wardtone/pipeline/html_report.hpp"
#include "wardtone/version.hpp"

namespace wardtone::app {
namespace {

std::string read_whole(const std::string& path) {
  std::ifstream stream(path, std::ios::binary);
  if (!stream) throw IoError(path, "cannot read back for the HTML page");
  std::ostringstream bytes;
  bytes << stream.rdbuf();
  return bytes.str();
}

std::string rendering_caption(const std::string& choice, double lwa) {
  return fmt::format("{}, Lwa = {:.4g} cd/m²", choice, lwa);
}

}  // namespace

ExtraOutputs::ExtraOutputs(const Job& job, const Analysis& analysis) : job_(job) {
  const ImageInfo& info = analysis.info;
  const bool html = job.html_path.has_value();
  if (job.visibility_path || html) {
    visibility_path_ = job.visibility_path ? *job.visibility_path : private_path("visibility.png");
    visibility_file_ = std::make_unique<OutputFile>(visibility_path_);
    visibility_ = std::make_unique<VisibilityAnalyser>(analysis, job.settings.encoding, visibility_file_.get());
  }
  if (job.falsecolor_path || html) {
    falsecolor_path_ = job.falsecolor_path ? *job.falsecolor_path : private_path("falsecolor.png");
    falsecolor_file_ = std::make_unique<OutputFile>(falsecolor_path_);
    auto range = false_color_range(job.falsecolor, analysis.luminance);
    falsecolor_ = std::make_unique<FalseColorWriter>(*falsecolor_file_, info.width, info.height, range,
                                                     job.falsecolor.contours,
                                                     std::string("wardtone ") + version_string);
  }
  if (html) {
    html_file_ = std::make_unique<OutputFile>(*job.html_path);
    histogram_ = std::make_unique<LuminanceHistogram>();
    thumbnails_ = std::make_unique<ThumbnailCollector>(info.width, info.height);
  }
}

ExtraOutputs::~ExtraOutputs() {
  // The private files are gone with their OutputFile objects or after commit;
  // the folder itself goes last.
  visibility_file_.reset();
  falsecolor_file_.reset();
  if (!private_directory_.empty()) {
    std::error_code ignored;
    std::filesystem::remove_all(private_directory_, ignored);
  }
}

std::string ExtraOutputs::private_path(const std::string& name) {
  if (private_directory_.empty()) {
    std::string pattern = (std::filesystem::temp_directory_path() / "wardtone-page-XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr)
      throw IoError(*job_.html_path, "cannot create a temporary folder for the page's pictures");
    private_directory_ = pattern;
  }
  return (private_directory_ / name).string();
}

std::vector<RowObserver*> ExtraOutputs::observers() {
  std::vector<RowObserver*> list;
  for (RowObserver* observer : std::initializer_list<RowObserver*>{visibility_.get(), falsecolor_.get(),
                                                                  histogram_.get(), thumbnails_.get()})
    if (observer) list.push_back(observer);
  return list;
}

std::vector<std::pair<std::string, double>> ExtraOutputs::report_fields() const {
  if (!visibility_) return {};
  return visibility_report_fields(visibility_->figures());
}

void ExtraOutputs::commit(const Analysis& analysis, const std::string& report_parameters) {
  if (visibility_file_) visibility_file_->commit();
  if (falsecolor_file_) falsecolor_file_->commit();
  if (!html_file_) return;

  const DisplayEncoding& encoding = job_.settings.encoding;
  HtmlReportContent page;
  page.title = std::filesystem::path(job_.input).filename().string();
  page.display_png = thumbnails_->render_png(display_matrix(analysis.info, analysis.n), encoding);
  page.display_caption = fmt::format("The display image ({}, Lwa = {:.4g} cd/m², n = {:.4g})",
                                     to_string(job_.settings.adaptation.kind), analysis.lwa, analysis.n);
  page.falsecolor_png = read_whole(falsecolor_path_);
  page.falsecolor_caption = "Luminance in false colour, cd/m²";
  page.visibility_png = read_whole(visibility_path_);
  page.visibility_caption = "Where the display keeps, loses or adds visible contrast";
  for (const auto& entry : visibility_legend) {
    HtmlVisibilityFigure figure;
    figure.label = entry.label;
    figure.fraction = visibility_->figures().fraction(visibility_->figures().count(entry.visibility_class));
    if (entry.painted) figure.colour = HtmlColour{entry.colour.red, entry.colour.green, entry.colour.blue};
    page.visibility_figures.push_back(figure);
  }
  page.parameters = {{"input", job_.input},
                     {"size", fmt::format("{} x {}", analysis.info.width, analysis.info.height)},
                     {"format", analysis.info.format},
                     {"units", analysis.info.absolute ? "absolute" : "relative"},
                     {"adaptation", to_string(job_.settings.adaptation.kind)},
                     {"Lwa", fmt::format("{:.6g} cd/m²", analysis.lwa)},
                     {"Ldmax", fmt::format("{:.6g} cd/m²", analysis.ldmax)},
                     {"Lda", fmt::format("{:.6g} cd/m²", analysis.lda)},
                     {"m", fmt::format("{:.6g}", analysis.m)},
                     {"n", fmt::format("{:.6g}", analysis.n)},
                     {"encoding", fmt::format("{}, {} bits, clip {}", encoding.transfer.name(), encoding.bits,
                                              encoding.clip == ClipMode::hue ? "hue" : "channel")},
                     {"parameters", report_parameters}};
  page.histogram = histogram_.get();
  page.lwa = analysis.lwa;
  page.lda = analysis.lda;
  page.displayable = displayable_world_range(analysis.n, encoding);

  // The other adaptation choices, each with Ward's factor for its Lwa.
  auto rendering = [&](const std::string& choice, double lwa, bool chosen) {
    double n = chosen ? analysis.n : ward_scale_factor(lwa, analysis.lda, analysis.ldmax);
    page.renderings.push_back(
        {rendering_caption(choice, lwa), thumbnails_->render_png(display_matrix(analysis.info, n), encoding), chosen});
  };
  const AdaptationKind kind = job_.settings.adaptation.kind;
  const bool whole_picture = job_.settings.gaze.fixations.empty() && !job_.settings.adaptation.region;
  rendering("mean", analysis.luminance.mean, kind == AdaptationKind::mean && whole_picture);
  rendering("logmean", analysis.luminance.logmean, kind == AdaptationKind::logmean && whole_picture);
  if (!whole_picture || (kind != AdaptationKind::mean && kind != AdaptationKind::logmean))
    rendering(fmt::format("{} (chosen)", to_string(kind)), analysis.lwa, true);
  const auto& fixations = job_.settings.gaze.fixations;
  for (std::size_t i = 0; i < analysis.fixation_lwa.size() && i < fixations.size(); ++i)
    rendering(fmt::format("looking at {:.0f},{:.0f}", fixations[i].x, fixations[i].y), analysis.fixation_lwa[i],
              false);
  page.warnings = analysis.warnings;

  std::string text = html_report(page);
  html_file_->write(text.data(), text.size());
  html_file_->commit();
}

}  // namespace wardtone::app
