// SPDX-License-Identifier: MIT
#include "convert/extra_outputs.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <memory>

#include "pipeline/html_report.hpp"
#include "viewer/viewer_page.hpp"
#include "wardtone/core/errors.hpp"
#include "wardtone/pipeline/data_mask.hpp"
#include "wardtone/version.hpp"

namespace wardtone::detail {
namespace {

// Bytes to a file and to memory at once: a map that is both written and
// embedded is encoded once.
class TeeSink final : public ByteSink {
 public:
  TeeSink(ByteSink& first, ByteSink& second) : first_(first), second_(second) {}
  const std::string& name() const override { return first_.name(); }
  void write(const void* bytes, std::size_t count) override {
    first_.write(bytes, count);
    second_.write(bytes, count);
  }

 private:
  ByteSink& first_;
  ByteSink& second_;
};

// A picture is in cd/m² when its file says so or the user scaled it.
bool in_candelas(const Mapping& mapping) {
  return mapping.info.absolute || mapping.settings.scale || mapping.settings.calibration;
}

// How the false colour is drawn for this picture: its unit, and which
// pixels carry no data (zeros, and what DataMask leaves out: outside a
// fisheye's image circle or the data window).
FalseColorStyle false_color_style(const FalseColorSettings& settings, const Mapping& mapping) {
  FalseColorStyle style;
  style.contours = settings.contours;
  style.legend = settings.legend;
  style.legend_size = settings.legend_size;
  style.unit = in_candelas(mapping) ? luminance_unit : relative_unit;
  style.software = std::string("wardtone ") + version_string;
  auto mask = std::make_shared<const DataMask>(mapping);
  if (!mask->whole()) style.outside = [mask](std::int64_t x, std::int64_t y) { return !mask->contains(x, y); };
  style.no_data_in_legend = style.outside || mapping.luminance.positive_pixels < mapping.luminance.pixels;
  return style;
}

std::string rendering_caption(const std::string& choice, double lwa) {
  return fmt::format("{}, Lwa = {:.4g} cd/m²", choice, lwa);
}

}  // namespace

ExtraOutputs::Picture ExtraOutputs::open_picture(const std::optional<std::string>& path, bool for_page) {
  Picture picture;
  if (path) picture.file = std::make_unique<OutputFile>(*path);
  if (for_page) picture.memory = std::make_unique<MemorySink>();
  if (picture.file && picture.memory) {
    picture.both = std::make_unique<TeeSink>(*picture.file, *picture.memory);
    picture.sink = picture.both.get();
  } else if (picture.file) {
    picture.sink = picture.file.get();
  } else {
    picture.sink = picture.memory.get();
  }
  return picture;
}

ExtraOutputs::ExtraOutputs(const ConvertRequest& request, const Mapping& mapping)
    : request_(request), mapping_(mapping) {
  const ImageInfo& info = mapping.info;
  const bool html = request.html_path.has_value();
  if (request.visibility_path || html) {
    visibility_png_ = open_picture(request.visibility_path, html);
    visibility_ = std::make_unique<VisibilityAnalyser>(mapping, visibility_png_.sink, true);
  }
  if (request.falsecolor_path || html) {
    falsecolor_png_ = open_picture(request.falsecolor_path, html);
    falsecolor_ = std::make_unique<FalseColorWriter>(*falsecolor_png_.sink, info.width, info.height,
                                                     false_color_map(request.falsecolor, mapping.luminance),
                                                     false_color_style(request.falsecolor, mapping));
  }
  if (request.report_path || html) gamut_ = std::make_unique<GamutCounter>(mapping);
  if (html) {
    html_file_ = std::make_unique<OutputFile>(*request.html_path);
    histogram_ = std::make_unique<LuminanceHistogram>();
    thumbnails_ = std::make_unique<ThumbnailCollector>(info.width, info.height);
    display_memory_ = std::make_unique<MemorySink>();
    display_png_ = std::make_unique<DisplayPngRecorder>(*display_memory_, info.width, info.height, mapping.encoding);
  }
  if (request.thumbnail_side > 0)
    frame_thumbnail_ = std::make_unique<ThumbnailCollector>(info.width, info.height, request.thumbnail_side);
  if (request.viewer_path) {
    viewer_file_ = std::make_unique<OutputFile>(*request.viewer_path);
    viewer_picture_ = std::make_unique<ViewerPicture>(info.width, info.height, request.viewer_size);
  }
}

ExtraOutputs::~ExtraOutputs() = default;

std::vector<RowObserver*> ExtraOutputs::observers() {
  std::vector<RowObserver*> list;
  for (RowObserver* observer : std::initializer_list<RowObserver*>{visibility_.get(), falsecolor_.get(),
                                                                  histogram_.get(), thumbnails_.get(),
                                                                  display_png_.get(), viewer_picture_.get(), gamut_.get(),
                                                                  frame_thumbnail_.get()})
    if (observer) list.push_back(observer);
  return list;
}

std::vector<std::pair<std::string, double>> ExtraOutputs::report_fields() const {
  std::vector<std::pair<std::string, double>> fields;
  if (visibility_) fields = visibility_report_fields(visibility_->figures());
  if (gamut_)
    for (auto& field : gamut_->report_fields()) fields.push_back(std::move(field));
  return fields;
}

std::string ExtraOutputs::thumbnail_png() const {
  return frame_thumbnail_ ? frame_thumbnail_->render_png(mapping_) : std::string();
}

void ExtraOutputs::finish() {
  if (html_file_) write_page();
  if (viewer_file_) {
    const std::string page = viewer_page(request_, mapping_, *viewer_picture_);
    viewer_file_->write(page.data(), page.size());
  }
}

void ExtraOutputs::commit() {
  if (visibility_png_.file) visibility_png_.file->commit();
  if (falsecolor_png_.file) falsecolor_png_.file->commit();
  if (html_file_) html_file_->commit();
  if (viewer_file_) viewer_file_->commit();
}

void ExtraOutputs::write_page() {
  const Mapping& mapping = mapping_;
  const DisplayEncoding& encoding = mapping.encoding;
  const ToneMapSettings& settings = mapping.settings;
  HtmlReportContent page;
  page.title = std::filesystem::path(request_.input).filename().string();
  page.subtitle = std::string(mapping.tone_operator->subtitle());
  page.display_png = display_memory_->bytes();
  page.display_caption = fmt::format("The display image ({}, Lwa = {:.4g} cd/m², n = {:.4g})",
                                     to_string(settings.adaptation.kind), mapping.lwa, mapping.n);
  page.falsecolor_png = falsecolor_png_.memory->bytes();
  page.falsecolor_caption =
      std::string("Luminance in false colour, ") + (in_candelas(mapping) ? "cd/m²" : "relative units");
  page.visibility_png = visibility_png_.memory->bytes();
  page.visibility_caption = "Where the display keeps, loses or adds visible contrast";
  for (const auto& entry : visibility_legend) {
    HtmlVisibilityFigure figure;
    figure.label = entry.label;
    figure.fraction = visibility_->figures().fraction(visibility_->figures().count(entry.visibility_class));
    if (entry.painted) figure.colour = HtmlColour{entry.colour.red, entry.colour.green, entry.colour.blue};
    page.visibility_figures.push_back(figure);
  }
  page.parameters = {{"input", request_.input},
                     {"size", fmt::format("{} x {}", mapping.info.width, mapping.info.height)},
                     {"format", mapping.info.format},
                     {"units", mapping.info.absolute ? "absolute" : "relative"},
                     {"adaptation", to_string(settings.adaptation.kind)},
                     {"Lwa", fmt::format("{:.6g} cd/m²", mapping.lwa)},
                     {"Ldmax", fmt::format("{:.6g} cd/m²", mapping.ldmax)},
                     {"Lda", fmt::format("{:.6g} cd/m²", mapping.lda)}};
  for (const auto& [name, value] : mapping.factors) page.parameters.emplace_back(name, fmt::format("{:.6g}", value));
  page.parameters.emplace_back("encoding", fmt::format("{}, {} bits, clip {}", encoding.transfer.name(), encoding.bits,
                                                       clip_mode_name(encoding.clip)));
  const Primaries& p = encoding.primaries;
  page.parameters.emplace_back(
      "display", fmt::format("{}: peak {:.6g} cd/m², {}, primaries R {} {}, G {} {}, B {} {}, white {} {}",
                             encoding.display, mapping.ldmax, encoding.transfer.name(), p.red.x, p.red.y, p.green.x,
                             p.green.y, p.blue.x, p.blue.y, p.white.x, p.white.y));
  page.parameters.emplace_back("parameters", mapping.description());
  page.histogram = histogram_.get();
  page.lwa = mapping.lwa;
  page.lda = mapping.lda;
  page.displayable = displayable_world_range(mapping.n, encoding);
  if (mapping.curve) {
    // The curve puts the samples' whole range on the display.
    const ToneCurve& curve = *mapping.curve;
    for (std::size_t k = 0; k < curve.log_display.size(); ++k)
      page.tone_curve.emplace_back(curve.world_luminance(k), std::exp(curve.log_display[k]));
    page.displayable = LuminanceRange{page.tone_curve.front().first, page.tone_curve.back().first};
  }

  // The other adaptation choices, each mapped by the same operator at its Lwa.
  auto rendering = [&](const std::string& choice, double lwa, std::optional<double> lwa_scotopic, bool chosen) {
    if (chosen) {
      page.renderings.push_back({rendering_caption(choice, lwa), thumbnails_->render_png(mapping), true});
      return;
    }
    try {
      page.renderings.push_back(
          {rendering_caption(choice, lwa), thumbnails_->render_png(mapping.with_adaptation(lwa, lwa_scotopic)), false});
    } catch (const InvalidSetting&) {
      // The operator is undefined there (mean-value mapping at Lwa = 0): no picture to show.
    }
  };
  const std::optional<LuminanceSummary>& rods = mapping.scotopic_luminance;
  const AdaptationKind kind = settings.adaptation.kind;
  const bool whole_picture = settings.gaze.fixations.empty() && !settings.adaptation.region;
  rendering("mean", mapping.luminance.mean, rods ? std::optional(rods->mean) : std::nullopt,
            kind == AdaptationKind::mean && whole_picture);
  rendering("logmean", mapping.luminance.logmean, rods ? std::optional(rods->logmean) : std::nullopt,
            kind == AdaptationKind::logmean && whole_picture);
  if (!whole_picture || (kind != AdaptationKind::mean && kind != AdaptationKind::logmean))
    rendering(fmt::format("{} (chosen)", to_string(kind)), mapping.lwa, mapping.lwa_scotopic, true);
  const auto& fixations = settings.gaze.fixations;
  for (std::size_t i = 0; i < mapping.fixation_lwa.size() && i < fixations.size(); ++i)
    rendering(fmt::format("looking at {:.0f},{:.0f}", fixations[i].x, fixations[i].y), mapping.fixation_lwa[i],
              std::nullopt, false);
  page.warnings = mapping.warnings;

  std::string text = html_report(page);
  html_file_->write(text.data(), text.size());
}

}  // namespace wardtone::detail
