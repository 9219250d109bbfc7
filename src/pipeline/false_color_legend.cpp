// SPDX-License-Identifier: MIT
// The false-colour legend: layout and text through cairo; the rest of the
// false-colour output needs no drawing library. In a shared build this file
// is the module libwardtone_cairo (false_color_legend_text.cpp opens it).
#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <new>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "pipeline/false_color.hpp"
#include "pipeline/false_color_legend_cairo.hpp"
#include "pipeline/false_color_legend_geometry.hpp"

namespace wardtone::cairo_legend {
namespace {

// Any sans-serif face fontconfig offers (DejaVu Sans on Debian); layout
// measures whatever it gets, so nothing depends on one font's metrics.
constexpr const char* font_family = "sans-serif";
constexpr double base_font_size = 13.0;  // at the base scale
constexpr double min_font_size = 7.0;    // below this, drop labels rather than shrink

struct SurfaceDeleter {
  void operator()(cairo_surface_t* surface) const { cairo_surface_destroy(surface); }
};
struct ContextDeleter {
  void operator()(cairo_t* context) const { cairo_destroy(context); }
};
using Surface = std::unique_ptr<cairo_surface_t, SurfaceDeleter>;
using Context = std::unique_ptr<cairo_t, ContextDeleter>;

void check(cairo_status_t status) {
  if (status == CAIRO_STATUS_SUCCESS) return;
  if (status == CAIRO_STATUS_NO_MEMORY) throw std::bad_alloc();
  throw std::runtime_error(std::string("cairo could not draw the false-colour legend: ") +
                           cairo_status_to_string(status));
}

// Cairo never returns null for these; failures are error objects whose
// status says why.
Surface make_surface(cairo_format_t format, int width, int height) {
  Surface surface(cairo_image_surface_create(format, width, height));
  check(cairo_surface_status(surface.get()));
  return surface;
}

Context make_context(cairo_surface_t* surface, double font_size) {
  Context context(cairo_create(surface));
  check(cairo_status(context.get()));
  cairo_select_font_face(context.get(), font_family, CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(context.get(), font_size);
  check(cairo_status(context.get()));
  return context;
}

struct Measured {
  double x_bearing = 0.0, y_bearing = 0.0, width = 0.0, height = 0.0;
};

class Measurer {
 public:
  Measurer() : surface_(make_surface(CAIRO_FORMAT_A8, 1, 1)), context_(make_context(surface_.get(), 1.0)) {}

  void set_size(double size) {
    cairo_set_font_size(context_.get(), size);
    cairo_font_extents(context_.get(), &font_);
    check(cairo_status(context_.get()));
  }
  double ascent() const { return font_.ascent; }
  double descent() const { return font_.descent; }

  Measured measure(const std::string& text) {
    cairo_text_extents_t extents;
    cairo_text_extents(context_.get(), text.c_str(), &extents);
    check(cairo_status(context_.get()));
    return {extents.x_bearing, extents.y_bearing, extents.width, extents.height};
  }

 private:
  Surface surface_;
  Context context_;
  cairo_font_extents_t font_{};
};

using legend_geometry::band_scale;
using legend_geometry::divide;
using legend_geometry::scaled;

// A text placed with its ink's left edge at `ink_left` and its baseline at
// `baseline`, with the pixel box it may touch clipped to the band.
LegendText place(const std::string& text, const Measured& ink, double ink_left, double baseline,
                 const LegendLayout& layout) {
  LegendText placed;
  placed.text = text;
  placed.x = ink_left - ink.x_bearing;
  placed.baseline = baseline;
  const double ink_top = baseline + ink.y_bearing;
  placed.left = std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor(ink_left)) - 1, 0, layout.width);
  placed.right =
      std::clamp<std::int64_t>(static_cast<std::int64_t>(std::ceil(ink_left + ink.width)) + 1, 0, layout.width);
  placed.top = std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor(ink_top)) - 1, 0, layout.height);
  placed.bottom =
      std::clamp<std::int64_t>(static_cast<std::int64_t>(std::ceil(ink_top + ink.height)) + 1, 0, layout.height);
  return placed;
}


struct Fitter {
  LegendLayout& layout;
  Measurer& measurer;
  std::int64_t margin;
  std::string unit_text;
  std::vector<std::string> labels;

  // Lays out `shown` labels spread evenly from the first entry to the last
  // at the measurer's current size; false (layout untouched but for swatch
  // bounds) when they do not fit.
  bool fit(double font_size, bool unit, std::int64_t shown) {
    const auto count = static_cast<std::int64_t>(layout.swatches.size());
    const double baseline = static_cast<double>(layout.text_top) + measurer.ascent();
    if (baseline + measurer.descent() > static_cast<double>(layout.text_bottom)) return false;
    std::int64_t left = margin;
    std::optional<LegendText> unit_placed;
    if (unit) {
      const Measured ink = measurer.measure(unit_text);
      const double unit_baseline = static_cast<double>(layout.height) / 2.0 - ink.y_bearing - ink.height / 2.0;
      unit_placed = place(unit_text, ink, static_cast<double>(margin), unit_baseline, layout);
      left = margin + static_cast<std::int64_t>(std::ceil(ink.width)) + margin;
    }
    const std::int64_t right = layout.width - margin;
    if (right - left < count) return false;
    divide(layout, left, right);
    std::vector<std::int64_t> indices;
    for (std::int64_t j = 0; j < shown; ++j)
      indices.push_back(shown == 1 ? 0 : (j * (count - 1) * 2 + (shown - 1)) / ((shown - 1) * 2));
    std::vector<LegendText> texts;
    double previous_right = -1e300;
    for (std::int64_t i : indices) {
      const auto& swatch = layout.swatches[static_cast<std::size_t>(i)];
      const Measured ink = measurer.measure(labels[static_cast<std::size_t>(i)]);
      if (ink.width > static_cast<double>(right - left)) return false;
      const double centre = static_cast<double>(swatch.x0 + swatch.x1) / 2.0;
      // Centred under its swatch, but pulled inside the swatch area at the
      // ends, so the first and last labels neither leave the picture nor
      // run into the unit.
      const double ink_left = std::clamp(centre - ink.width / 2.0, static_cast<double>(left),
                                         static_cast<double>(right) - ink.width);
      if (ink_left < previous_right + static_cast<double>(margin)) return false;
      previous_right = ink_left + ink.width;
      texts.push_back(place(labels[static_cast<std::size_t>(i)], ink, ink_left, baseline, layout));
    }
    for (std::int64_t i : indices) layout.swatches[static_cast<std::size_t>(i)].labelled = true;
    if (unit_placed) texts.push_back(*unit_placed);
    layout.texts = std::move(texts);
    layout.font_size = font_size;
    layout.unit_shown = unit;
    return true;
  }
};

}  // namespace

// A right-hand legend: the unit at the top, the swatches stacked below it,
// the labels beside them centred on their swatches. The largest font at
// which every label fits; failing that, every second, third ... label (the
// ends kept); failing that, swatches alone.
LegendLayout column_layout(const LegendRequest& request, const FalseColorMap& map) {
  LegendLayout layout = legend_geometry::frame(request, map);
  const double scale = legend_geometry::request_scale(request);
  const std::int64_t margin = scaled(6.0, scale), swatch_width = scaled(20.0, scale), gap = scaled(5.0, scale);
  const std::int64_t text_left = margin + swatch_width + gap;
  const std::int64_t bottom = layout.height - margin;
  std::vector<std::string> labels;
  for (const LegendSwatch& swatch : layout.swatches)
    labels.push_back(swatch.no_data ? no_data_label : legend_label(swatch.value));
  const auto count = static_cast<std::int64_t>(labels.size());
  Measurer measurer;
  for (double size = base_font_size * scale; size >= min_font_size; size *= 0.9) {
    measurer.set_size(size);
    const Measured unit = measurer.measure(request.unit);
    const double line = measurer.ascent() + measurer.descent();
    const bool unit_fits = unit.width <= static_cast<double>(layout.width - 2 * margin);
    const std::int64_t top = margin + (unit_fits ? static_cast<std::int64_t>(std::ceil(line)) + margin : 0);
    if (bottom - top < count) continue;
    legend_geometry::divide_column(layout, margin, margin + swatch_width, top, bottom);
    for (std::int64_t every = 1; every < count || every == 1; ++every) {
      std::vector<LegendText> texts;
      bool fits = true;
      double previous_top = 1e300;  // labels go bottom to top: no data, then the lowest value up
      std::vector<std::int64_t> order;
      if (layout.swatches.back().no_data) order.push_back(count - 1);
      for (std::int64_t i = 0; i < count; ++i)
        if (!layout.swatches[static_cast<std::size_t>(i)].no_data) order.push_back(i);
      for (std::int64_t i : order) {
        if (!fits) break;
        const bool shown = i % every == 0 || i == count - 1 || layout.swatches[static_cast<std::size_t>(i)].no_data;
        if (!shown) continue;
        const LegendSwatch& swatch = layout.swatches[static_cast<std::size_t>(i)];
        const Measured ink = measurer.measure(labels[static_cast<std::size_t>(i)]);
        const double middle = static_cast<double>(swatch.y0 + swatch.y1) / 2.0;
        const double ink_top = std::clamp(middle - ink.height / 2.0, static_cast<double>(top),
                                          static_cast<double>(bottom) - ink.height);
        fits = ink.width <= static_cast<double>(layout.width - margin - text_left) &&
               ink_top + ink.height + static_cast<double>(margin) / 2.0 <= previous_top;
        previous_top = ink_top;
        texts.push_back(place(labels[static_cast<std::size_t>(i)], ink, static_cast<double>(text_left),
                              ink_top - ink.y_bearing, layout));
      }
      if (!fits) continue;
      for (std::int64_t i = 0; i < count; ++i)
        layout.swatches[static_cast<std::size_t>(i)].labelled =
            i % every == 0 || i == count - 1 || layout.swatches[static_cast<std::size_t>(i)].no_data;
      if (unit_fits)
        texts.push_back(place(request.unit, unit, static_cast<double>(margin),
                              static_cast<double>(margin) + measurer.ascent(), layout));
      layout.texts = std::move(texts);
      layout.font_size = size;
      layout.unit_shown = unit_fits;
      return layout;
    }
  }
  legend_geometry::divide_column(layout, margin, std::min(margin + swatch_width, layout.width), margin, bottom);
  return layout;
}

LegendLayout legend_layout(const LegendRequest& request, const FalseColorMap& map) {
  if (request.placement == LegendPlacement::right) return column_layout(request, map);
  LegendLayout layout = legend_geometry::frame(request, map);
  const double scale = legend_geometry::request_scale(request);
  const std::int64_t width = layout.width;
  Measurer measurer;
  Fitter fitter{layout, measurer, scaled(6.0, scale), request.unit, {}};
  for (const LegendSwatch& swatch : layout.swatches)
    fitter.labels.push_back(swatch.no_data ? no_data_label : legend_label(swatch.value));
  std::vector<double> sizes;
  for (double size = base_font_size * scale; size >= min_font_size; size *= 0.9) sizes.push_back(size);
  const auto count = static_cast<std::int64_t>(layout.swatches.size());
  for (bool unit : {true, false}) {
    for (double size : sizes) {
      measurer.set_size(size);
      if (fitter.fit(size, unit, count)) return layout;
    }
    // The unit earns its room only beside two labels at least: the ends.
    measurer.set_size(sizes.back());
    for (std::int64_t shown = count - 1; shown >= (unit ? 2 : 1); --shown)
      if (fitter.fit(sizes.back(), unit, shown)) return layout;
  }
  // No text fits: swatches alone, inside the margins while they leave a
  // pixel per swatch.
  const std::int64_t margin = fitter.margin;
  if (width - 2 * margin >= count)
    divide(layout, margin, width - margin);
  else
    divide(layout, 0, width);
  layout.texts.clear();
  layout.font_size = 0.0;
  layout.unit_shown = false;
  return layout;
}

LegendLayout category_legend_layout(std::int64_t width, std::span<const LegendCategory> entries) {
  if (width < 1) throw std::invalid_argument("category_legend_layout: the width must be at least 1");
  if (entries.empty()) throw std::invalid_argument("category_legend_layout: no entries");
  const double scale = band_scale(width);
  const std::int64_t swatch = scaled(12.0, scale), gap = scaled(5.0, scale), margin = scaled(6.0, scale);
  LegendLayout layout;
  layout.width = width;
  for (const LegendCategory& entry : entries)
    layout.swatches.push_back({0, 0, 0.0, entry.colour, false, false, 0, 0});
  Measurer measurer;
  for (double size = 12.0 * scale; size >= min_font_size; size *= 0.9) {
    measurer.set_size(size);
    std::vector<Measured> inks;
    std::vector<std::int64_t> widths;
    bool fits = true;
    for (const LegendCategory& entry : entries) {
      inks.push_back(measurer.measure(entry.label));
      widths.push_back(swatch + gap + static_cast<std::int64_t>(std::ceil(inks.back().width)));
      fits = fits && widths.back() <= width - 2 * margin;
    }
    if (!fits) continue;
    legend_geometry::flow(layout, widths, scale);
    for (std::size_t i = 0; i < entries.size(); ++i) {
      LegendSwatch& box = layout.swatches[i];
      box.labelled = true;
      // The label's ink centred on its swatch's row.
      const double middle = static_cast<double>(box.y0 + box.y1) / 2.0;
      const double baseline = middle - inks[i].y_bearing - inks[i].height / 2.0;
      layout.texts.push_back(
          place(entries[i].label, inks[i], static_cast<double>(box.x0 + swatch + gap), baseline, layout));
    }
    layout.font_size = size;
    return layout;
  }
  legend_geometry::flow(layout, std::vector<std::int64_t>(entries.size(), swatch), scale);
  return layout;
}

std::vector<LegendCoverage> label_coverage(const LegendLayout& layout) {
  std::vector<LegendCoverage> labels;
  for (const LegendText& text : layout.texts) {
    LegendCoverage coverage;
    coverage.left = text.left;
    coverage.top = text.top;
    coverage.width = text.right - text.left;
    coverage.height = text.bottom - text.top;
    if (coverage.width <= 0 || coverage.height <= 0) continue;
    // Labels are a few font sizes wide, far inside cairo's 32767 px limit.
    Surface surface = make_surface(CAIRO_FORMAT_A8, static_cast<int>(coverage.width), static_cast<int>(coverage.height));
    Context context = make_context(surface.get(), layout.font_size);
    cairo_set_source_rgba(context.get(), 0.0, 0.0, 0.0, 1.0);
    cairo_move_to(context.get(), text.x - static_cast<double>(text.left), text.baseline - static_cast<double>(text.top));
    cairo_show_text(context.get(), text.text.c_str());
    check(cairo_status(context.get()));
    cairo_surface_flush(surface.get());
    const unsigned char* data = cairo_image_surface_get_data(surface.get());
    const auto stride = static_cast<std::size_t>(cairo_image_surface_get_stride(surface.get()));
    const auto row_bytes = static_cast<std::size_t>(coverage.width);
    coverage.alpha.resize(row_bytes * static_cast<std::size_t>(coverage.height));
    for (std::size_t y = 0; y < static_cast<std::size_t>(coverage.height); ++y)
      std::copy_n(data + y * stride, row_bytes, coverage.alpha.begin() + static_cast<std::ptrdiff_t>(y * row_bytes));
    labels.push_back(std::move(coverage));
  }
  return labels;
}

}  // namespace wardtone::cairo_legend

#if WARDTONE_IN_MODULE
// The module's entries (false_color_legend_text.cpp finds them with dlsym):
// C names, results through a reference since C linkage returns no class.
extern "C" void wardtone_cairo_legend_layout(const wardtone::LegendRequest& request, const wardtone::FalseColorMap& map,
                                             wardtone::LegendLayout& layout) {
  layout = wardtone::cairo_legend::legend_layout(request, map);
}
extern "C" void wardtone_cairo_category_legend_layout(std::int64_t width,
                                                      std::span<const wardtone::LegendCategory> entries,
                                                      wardtone::LegendLayout& layout) {
  layout = wardtone::cairo_legend::category_legend_layout(width, entries);
}
extern "C" void wardtone_cairo_label_coverage(const wardtone::LegendLayout& layout,
                                              std::vector<wardtone::LegendCoverage>& labels) {
  labels = wardtone::cairo_legend::label_coverage(layout);
}
#endif
