// SPDX-License-Identifier: MIT
#include "pipeline/visibility.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <span>
#include <stdexcept>

#include "pipeline/false_color.hpp"
#include "wardtone/core/histogram.hpp"
#include "wardtone/core/ward.hpp"
#include "wardtone/formats/png.hpp"

namespace wardtone {
namespace {

double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

std::string map_description() {
  std::string text = "wardtone visibility map, each pixel against its 4-neighbours:";
  for (const VisibilityLegendEntry& entry : visibility_legend) {
    if (entry.painted)
      text += fmt::format(" {} = rgb({},{},{});", entry.key, entry.colour.red, entry.colour.green, entry.colour.blue);
    else
      text += fmt::format(" {} = dimmed grey picture.", entry.key);
  }
  return text;
}

}  // namespace

const VisibilityLegendEntry& visibility_legend_entry(VisibilityClass visibility_class) {
  for (const VisibilityLegendEntry& entry : visibility_legend)
    if (entry.visibility_class == visibility_class) return entry;
  throw std::logic_error("visibility class without a legend entry");
}

double VisibilityFigures::fraction(std::int64_t count) const {
  return pixels > 0 ? static_cast<double>(count) / static_cast<double>(pixels) : 0.0;
}

std::int64_t VisibilityFigures::count(VisibilityClass visibility_class) const {
  switch (visibility_class) {
    case VisibilityClass::invisible_both:
      return invisible_both;
    case VisibilityClass::visible_both:
      return visible_both;
    case VisibilityClass::lost_clipped_high:
      return lost_clipped_high;
    case VisibilityClass::lost_crushed_low:
      return lost_crushed_low;
    case VisibilityClass::lost_quantisation:
      return lost_quantisation;
    case VisibilityClass::shown_not_in_world:
      return shown_not_in_world;
  }
  return 0;
}

std::vector<std::pair<std::string, double>> visibility_report_fields(const VisibilityFigures& figures) {
  std::vector<std::pair<std::string, double>> fields;
  fields.emplace_back("visib_pixels", static_cast<double>(figures.pixels));
  // Legend order, which puts invisible_both last.
  for (const VisibilityLegendEntry& entry : visibility_legend)
    fields.emplace_back(std::string("visib_") + entry.key, figures.fraction(figures.count(entry.visibility_class)));
  fields.emplace_back("visib_world_threshold", figures.world_threshold);
  fields.emplace_back("visib_display_threshold", figures.display_threshold);
  return fields;
}

namespace {

// The map's classes as legend entries; the class that is not painted shows
// as a grey, as the dimmed picture does.
std::vector<LegendCategory> visibility_categories() {
  std::vector<LegendCategory> categories;
  for (const VisibilityLegendEntry& entry : visibility_legend) {
    const Rgb8 colour = entry.painted ? entry.colour : Rgb8{96, 96, 96};
    categories.push_back({{colour.red, colour.green, colour.blue}, entry.label});
  }
  return categories;
}

}  // namespace

VisibilityAnalyser::VisibilityAnalyser(const Mapping& analysis, ByteSink* map, bool legend)
    : width_(analysis.info.width),
      height_(analysis.info.height),
      data_(analysis),
      ldmax_(analysis.ldmax),
      clip_(analysis.encoding.clip),
      max_code_(analysis.encoding.bits >= 1 && analysis.encoding.bits <= 16 ? (1u << analysis.encoding.bits) - 1u : 0u),
      display_weights_(luminance_weights(analysis.encoding.primaries).value()),
      map_quantiser_(TransferFunction{}, 8) {
  if (width_ <= 0 || height_ <= 0) throw std::invalid_argument("visibility: the picture has no pixels");
  if (max_code_ == 0) throw std::invalid_argument("display bit depth must be 1 to 16");
  figures_.world_threshold = blackwell_threshold(analysis.lwa);
  figures_.display_threshold = blackwell_threshold(analysis.lda);
  if (analysis.curve && analysis.foveal) {
    foveal_ = analysis.foveal;
    // Judged by the threshold the curve's ceiling was built with: the human
    // ceiling promises no step above dLt(Ld) / dLt(Lw) in Ferwerda's terms.
    const bool human = analysis.settings.visibility.ceiling == Ceiling::human;
    auto threshold = [human](double la) { return human ? human_threshold(la) : blackwell_threshold(la); };
    for (double la : foveal_->seen()) {
      const bool usable = la >= 0.0 && std::isfinite(la);
      cell_world_threshold_.push_back(usable ? threshold(la) : figures_.world_threshold);
      cell_display_threshold_.push_back(usable ? threshold(analysis.curve->display_luminance(la))
                                               : figures_.display_threshold);
    }
  }

  // One decode per code rather than three pow calls per pixel.
  decoded_.resize(static_cast<std::size_t>(max_code_) + 1);
  for (std::uint32_t code = 0; code <= max_code_; ++code)
    decoded_[code] = analysis.encoding.transfer.decode(static_cast<double>(code) / static_cast<double>(max_code_));

  if (!analysis.encoding.icc_profile.empty()) {
    icc_ = std::make_unique<const detail::IccTransform>(analysis.encoding.icc_profile, analysis.encoding.primaries,
                                                         analysis.encoding.intent, analysis.encoding.bits);
    icc_emitted_.resize(static_cast<std::size_t>(width_) * 3);
  }
  // HLG codes hold the scene signal; the display's OOTF makes the light.
  if (analysis.encoding.transfer.kind == TransferFunction::Kind::hlg)
    hlg_ = HlgOotf{display_weights_, analysis.encoding.transfer.hlg_system_gamma()};

  // Slots are y % 3: a picture of one or two rows uses as many.
  for (std::size_t slot = 0; slot < std::min<std::size_t>(window_.size(), static_cast<std::size_t>(height_)); ++slot) {
    StateRow& states = window_[slot];
    const auto columns = static_cast<std::size_t>(width_);
    states.world.resize(columns);
    states.shown.resize(columns);
    states.clipped.resize(columns);
    states.flags.resize(columns);
  }
  if (map) {
    if (legend) {
      const std::vector<LegendCategory> categories = visibility_categories();
      legend_ = std::make_unique<LegendBand>(category_legend_layout(width_, categories));
    }
    png::WriterSettings settings;
    settings.width = width_;
    settings.height = height_ + (legend_ ? legend_->layout().height : 0);
    settings.bits = 8;
    settings.text.emplace_back(
        "Description",
        map_description() +
            (legend_ ? fmt::format(" The bottom {} rows are its legend.", legend_->layout().height) : std::string()));
    map_writer_ = png::make_writer(*map, settings);
    map_row_.resize(static_cast<std::size_t>(width_) * 3);
  }
}

VisibilityAnalyser::~VisibilityAnalyser() = default;

bool VisibilityAnalyser::classified(std::int64_t x, std::int64_t y) const { return data_.contains(x, y); }

void VisibilityAnalyser::observe(const RenderedRow& row) {
  if (finished_) throw std::logic_error("visibility: a row after finish()");
  if (row.y != next_row_)
    throw std::logic_error(fmt::format("visibility: row {} arrived where row {} was due", row.y, next_row_));
  if (row.y >= height_) throw std::invalid_argument("visibility: more rows than the picture has");
  const auto width = static_cast<std::size_t>(width_);
  if (row.luminance.size() != width || row.display_linear.size() != width * 3 || row.codes.size() != width * 3)
    throw std::invalid_argument("visibility: the row does not have the picture's width");
  store_row(row);
  // A row is complete once the row below it is known.
  if (row.y >= 1) classify_row(row.y - 1);
  ++next_row_;
}

void VisibilityAnalyser::finish() {
  if (finished_) return;
  if (next_row_ != height_)
    throw std::logic_error(fmt::format("visibility: finish() after {} of {} rows", next_row_, height_));
  classify_row(height_ - 1);
  finished_ = true;
  if (map_writer_ && legend_) {
    for (std::int64_t y = 0; y < legend_->layout().height; ++y) {
      legend_->row(y, map_row_);
      map_writer_->write_row(std::as_bytes(std::span(map_row_)));
    }
  }
  if (map_writer_) map_writer_->finish();
}

void VisibilityAnalyser::store_row(const RenderedRow& row) {
  StateRow& states = window_row(row.y);
  for (std::size_t i = 0; i < row.codes.size(); ++i)
    if (row.codes[i] > max_code_)
      throw std::invalid_argument(fmt::format("visibility: a display code above {} in row {}", max_code_, row.y));
  const std::size_t columns = states.world.size();
  if (icc_) icc_->emitted(row.codes.data(), icc_emitted_.data(), columns);
  for (std::size_t x = 0; x < columns; ++x) {
    const std::uint16_t* codes = &row.codes[3 * x];
    const Vec3 unclipped{row.display_linear[3 * x], row.display_linear[3 * x + 1], row.display_linear[3 * x + 2]};
    const Vec3 emitted = icc_ ? Vec3{icc_emitted_[3 * x], icc_emitted_[3 * x + 1], icc_emitted_[3 * x + 2]}
                              : Vec3{decoded_[codes[0]], decoded_[codes[1]], decoded_[codes[2]]};
    states.world[x] = row.luminance[x];
    states.shown[x] = ldmax_ * (hlg_ ? hlg_->display_luminance(emitted) : dot(display_weights_, emitted));
    states.clipped[x] = ldmax_ * dot(display_weights_, clip_to_display(unclipped, clip_, display_weights_));
    const bool over = clipped_high(unclipped, clip_, display_weights_);
    const bool under = !(unclipped[0] >= 0.0) || !(unclipped[1] >= 0.0) || !(unclipped[2] >= 0.0);
    const bool black = codes[0] == 0 && codes[1] == 0 && codes[2] == 0;
    states.flags[x] = static_cast<std::uint8_t>((over ? over_flag : 0) | (under ? under_flag : 0) |
                                                (black ? black_flag : 0));
  }
}

VisibilityAnalyser::PixelState VisibilityAnalyser::state(std::int64_t x, std::int64_t y) const {
  const StateRow& states = window_[static_cast<std::size_t>(y % 3)];
  const auto i = static_cast<std::size_t>(x);
  PixelState p;
  p.world = states.world[i];
  p.shown = states.shown[i];
  p.clipped = states.clipped[i];
  p.over = (states.flags[i] & over_flag) != 0;
  p.under = (states.flags[i] & under_flag) != 0;
  p.black = (states.flags[i] & black_flag) != 0;
  return p;
}

VisibilityAnalyser::PixelState VisibilityAnalyser::judged_state(std::int64_t x, std::int64_t y) const {
  PixelState p = state(x, y);
  if (foveal_) {
    const std::size_t cell = foveal_->cell_of(x, y);
    p.world_threshold = cell_world_threshold_[cell];
    p.display_threshold = cell_display_threshold_[cell];
  } else {
    p.world_threshold = figures_.world_threshold;
    p.display_threshold = figures_.display_threshold;
  }
  return p;
}

void VisibilityAnalyser::classify_row(std::int64_t y) {
  const StateRow& states = window_row(y);
  for (std::int64_t x = 0; x < width_; ++x) {
    const bool counted = classified(x, y);
    const VisibilityClass visibility_class = counted ? classify_pixel(x, y) : VisibilityClass::invisible_both;
    if (counted) {
      ++figures_.pixels;
      switch (visibility_class) {
        case VisibilityClass::invisible_both:
          ++figures_.invisible_both;
          break;
        case VisibilityClass::visible_both:
          ++figures_.visible_both;
          break;
        case VisibilityClass::lost_clipped_high:
          ++figures_.lost_clipped_high;
          break;
        case VisibilityClass::lost_crushed_low:
          ++figures_.lost_crushed_low;
          break;
        case VisibilityClass::lost_quantisation:
          ++figures_.lost_quantisation;
          break;
        case VisibilityClass::shown_not_in_world:
          ++figures_.shown_not_in_world;
          break;
      }
    }
    if (!map_writer_) continue;
    const VisibilityLegendEntry& entry = visibility_legend_entry(visibility_class);
    Rgb8 colour = entry.colour;
    if (!counted) {
      // Outside the image circle (or the data window) nothing is judged, so
      // nothing is shown: black, as a photograph's border already is, not
      // the dimmed picture that stands for "invisible in both".
      colour = Rgb8{0, 0, 0};
    } else if (!entry.painted) {
      const double dimmed = visibility_map_dimming * states.shown[static_cast<std::size_t>(x)] / ldmax_;
      const auto grey = static_cast<std::uint8_t>(map_quantiser_.code(dimmed));
      colour = Rgb8{grey, grey, grey};
    }
    const auto i = static_cast<std::size_t>(x) * 3;
    map_row_[i] = colour.red;
    map_row_[i + 1] = colour.green;
    map_row_[i + 2] = colour.blue;
  }
  if (map_writer_) map_writer_->write_row(std::as_bytes(std::span(map_row_)));
}

VisibilityClass VisibilityAnalyser::classify_pixel(std::int64_t x, std::int64_t y) {
  const PixelState p = judged_state(x, y);
  // NaN steps (a non-finite luminance) fail every comparison: no step.
  double largest_world = 0.0, largest_display = 0.0;
  std::optional<PixelState> most_different;  // the neighbour of the largest world step
  const std::int64_t neighbours[4][2] = {{x - 1, y}, {x + 1, y}, {x, y - 1}, {x, y + 1}};
  for (const auto& [qx, qy] : neighbours) {
    if (!classified(qx, qy)) continue;
    const PixelState q = state(qx, qy);
    const double world_step = std::abs(p.world - q.world);
    const double display_step = std::abs(p.shown - q.shown);
    if (world_step > largest_world) {
      largest_world = world_step;
      most_different = q;
    }
    if (display_step > largest_display) largest_display = display_step;
  }
  const bool in_world = most_different.has_value() && largest_world >= p.world_threshold;
  const bool on_display = largest_display >= p.display_threshold;
  if (in_world && on_display) return VisibilityClass::visible_both;
  if (in_world) return loss_reason(p, *most_different);
  if (on_display) return VisibilityClass::shown_not_in_world;
  return VisibilityClass::invisible_both;
}

VisibilityClass VisibilityAnalyser::loss_reason(const PixelState& p, const PixelState& q) const {
  const double clipped_step = std::abs(p.clipped - q.clipped);
  const bool clipping_loses_it = !(clipped_step >= p.display_threshold);
  if (clipping_loses_it && (p.over || q.over)) return VisibilityClass::lost_clipped_high;
  if (clipping_loses_it && (p.under || q.under)) return VisibilityClass::lost_crushed_low;
  if (p.black || q.black) return VisibilityClass::lost_crushed_low;
  return VisibilityClass::lost_quantisation;
}

}  // namespace wardtone
