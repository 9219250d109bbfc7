// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "wardtone/core/display.hpp"
#include "pipeline/luminance_histogram.hpp"

namespace wardtone {

// An sRGB colour for a swatch. The page's own type, so that it depends on
// none of the outputs it shows (visibility.hpp's Rgb8 converts field by field).
struct HtmlColour {
  std::uint8_t r = 0, g = 0, b = 0;
};

// A span of world luminances, cd/m².
struct LuminanceRange {
  double low = 0.0;
  double high = 0.0;
};

// The world luminances a neutral pixel can have and still land between the
// first non-zero code and full scale on the display: from the linear value
// that rounds to code 1 (transfer.decode(0.5 / (2^bits - 1))) to 1, divided
// by n. Throws std::invalid_argument for n <= 0 or non-finite, and as
// DisplayQuantiser does for the encoding.
LuminanceRange displayable_world_range(double n, const DisplayEncoding& encoding);

// One class of the visibility map with its share of the pixels.
struct HtmlVisibilityFigure {
  std::string label;                 // plain text, escaped on output
  double fraction = 0.0;             // share of the pixels, 0..1
  std::optional<HtmlColour> colour;  // the map legend's colour for the class; none: no swatch
};

// The picture under another adaptation choice, side by side with the rest.
struct HtmlRendering {
  std::string caption;  // plain text, e.g. "mean, Lwa = 1326 cd/m²"
  std::string png;      // PNG bytes (ThumbnailCollector::render_png)
  bool chosen = false;  // the choice the main output used: highlighted
};

// What the page shows. Every part is optional: an empty PNG, an empty list,
// a null histogram or a NaN marker leaves its part out. PNGs are bytes, not
// paths (html_report throws std::invalid_argument for anything that is not a
// PNG, which catches a path passed by mistake). Text is plain UTF-8; the
// page escapes it.
struct HtmlReportContent {
  std::string title;  // e.g. the input's file name
  std::string subtitle;  // the operator's one sentence (ToneOperator::subtitle): plain text without markup, not escaped

  std::string display_png;  // the display image, or a thumbnail of it when the output is large
  std::string display_caption;
  std::string falsecolor_png;  // with its legend band, as that output draws it
  std::string falsecolor_caption;
  std::string visibility_png;
  std::string visibility_caption;
  std::vector<HtmlVisibilityFigure> visibility_figures;

  std::vector<std::pair<std::string, std::string>> parameters;  // rows of the table, already formatted

  const LuminanceHistogram* histogram = nullptr;          // not owned; must outlive the html_report() call
  double lwa = std::numeric_limits<double>::quiet_NaN();  // world adaptation, cd/m²: a marker
  double lda = std::numeric_limits<double>::quiet_NaN();  // display adaptation, cd/m²: a marker
  std::optional<LuminanceRange> displayable;              // shaded band (displayable_world_range)
  // A tone curve's knots, world -> display luminance (cd/m²), drawn over the
  // histogram on a log display axis; empty for a single factor.
  std::vector<std::pair<double, double>> tone_curve{};

  std::vector<HtmlRendering> renderings;
  std::vector<std::string> warnings;
};

// One self-contained HTML5 page: inline CSS, pictures as data: URIs, the
// histogram as inline SVG, no script and nothing fetched (a Content Security
// Policy says so to the browser).
std::string html_report(const HtmlReportContent& content);

// The histogram figure alone (what the page embeds): bars of the share of
// pixels per bin, one labelled tick per decade on a log10 cd/m² axis, a
// shaded band for `displayable` and vertical markers for Lwa and Lda (NaN:
// none). The axis covers the occupied bins, the markers and the band, to
// whole decades, within the histogram's own range. For tests and for
// callers that want the figure elsewhere.
// `tone_curve` (world -> display knots, cd/m²), when given, is drawn over
// the bars against a log display-luminance axis on the right.
std::string histogram_svg(const LuminanceHistogram& histogram, double lwa, double lda,
                          const std::optional<LuminanceRange>& displayable,
                          std::span<const std::pair<double, double>> tone_curve = {});

// A self-contained page's start, through <body>: the document type, the
// policy that refuses every fetch, the title and the inline style sheet.
std::string html_page_head(std::string_view title, std::string_view css);

// Text for HTML content and attribute values: made valid UTF-8
// (valid_utf8), then & < > " ' as references.
std::string html_escape(std::string_view text);

// Standard base64 (RFC 4648, with padding), for data: URIs.
std::string base64_encode(std::string_view bytes);

}  // namespace wardtone
