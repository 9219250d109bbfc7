// SPDX-License-Identifier: MIT
// The legend's functions in a build with cairo: straight to
// false_color_legend.cpp, or, in a shared build, through the module
// libwardtone_cairo, opened by the first legend, so that a run without one
// does not load cairo, X11 and fontconfig.
#include <utility>

#include "pipeline/false_color.hpp"
#include "pipeline/false_color_legend_cairo.hpp"
#include "wardtone/config.hpp"

#if WARDTONE_CODEC_MODULES
#include "modules/module_loader.hpp"
#endif

namespace wardtone {

#if WARDTONE_CODEC_MODULES
namespace {

template <typename Function>
Function* cairo_entry(const char* symbol) {
  return modules::function<Function>("cairo", symbol, "false-colour legend", "its text", "cairo");
}

}  // namespace

LegendLayout legend_layout(const LegendRequest& request, const FalseColorMap& map) {
  LegendLayout layout;
  cairo_entry<void(const LegendRequest&, const FalseColorMap&, LegendLayout&)>("wardtone_cairo_legend_layout")(
      request, map, layout);
  return layout;
}

LegendLayout category_legend_layout(std::int64_t width, std::span<const LegendCategory> entries) {
  LegendLayout layout;
  cairo_entry<void(std::int64_t, std::span<const LegendCategory>, LegendLayout&)>(
      "wardtone_cairo_category_legend_layout")(width, entries, layout);
  return layout;
}

LegendBand::LegendBand(LegendLayout layout) : layout_(std::move(layout)) {
  cairo_entry<void(const LegendLayout&, std::vector<LegendCoverage>&)>("wardtone_cairo_label_coverage")(layout_,
                                                                                                       coverage_);
}
#else
LegendLayout legend_layout(const LegendRequest& request, const FalseColorMap& map) {
  return cairo_legend::legend_layout(request, map);
}

LegendLayout category_legend_layout(std::int64_t width, std::span<const LegendCategory> entries) {
  return cairo_legend::category_legend_layout(width, entries);
}

LegendBand::LegendBand(LegendLayout layout)
    : layout_(std::move(layout)), coverage_(cairo_legend::label_coverage(layout_)) {}
#endif

}  // namespace wardtone
