// SPDX-License-Identifier: MIT
#include "pipeline/html_report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <stdexcept>

#include "core/display_quantiser.hpp"
#include "wardtone/core/text.hpp"
#include "wardtone/version.hpp"

namespace wardtone {
namespace {

// The histogram's drawing, in SVG user units (CSS pixels at scale 1).
constexpr double svg_width = 760.0, svg_height = 292.0;
constexpr double plot_left = 62.0, plot_right = 742.0;  // room for the share labels on the left
constexpr double plot_top = 40.0, plot_bottom = 240.0;  // two rows of marker labels above
constexpr double plot_width = plot_right - plot_left, plot_height = plot_bottom - plot_top;

// Colours the legend repeats; the bar colour is one the Chromium test looks for.
constexpr const char* bar_colour = "#3465a4";
constexpr const char* band_colour = "#fbe7a1";
constexpr const char* lwa_colour = "#d95f02";
constexpr const char* lda_colour = "#6a3d9a";
constexpr const char* curve_colour = "#1b9e77";

std::string format_number(double value) {
  if (!std::isfinite(value)) return "–";
  return fmt::format("{:.4g}", value);
}

// Luminance labels for whole decades: plain numbers where they are short,
// 10 with a superscript exponent elsewhere.
std::string decade_label(int k) {
  if (k >= -3 && k <= 3) {
    if (k >= 0) return fmt::format("{:.0f}", std::pow(10.0, k));
    return fmt::format("{:.{}f}", std::pow(10.0, k), -k);
  }
  static constexpr std::array<const char*, 10> digits = {"⁰", "¹", "²", "³", "⁴", "⁵", "⁶", "⁷", "⁸", "⁹"};
  std::string label = "10";
  if (k < 0) label += "⁻";
  for (char c : std::to_string(std::abs(k))) label += digits[static_cast<std::size_t>(c - '0')];
  return label;
}

std::string format_percent(double fraction) {
  if (!std::isfinite(fraction)) return "–";
  const double percent = 100.0 * fraction;
  if (percent == 0.0) return "0 %";
  if (std::abs(percent) >= 1.0) return fmt::format("{:.1f} %", percent);
  return fmt::format("{:.2g} %", percent);
}

bool usable_luminance(double value) { return std::isfinite(value) && value > 0.0; }

struct PngSize {
  std::uint32_t width = 0, height = 0;
};

std::uint32_t big_endian_32(std::string_view bytes, std::size_t at) {
  auto byte = [&](std::size_t i) { return static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[at + i])); };
  return (byte(0) << 24) | (byte(1) << 16) | (byte(2) << 8) | byte(3);
}

// The size from the IHDR chunk, so that the page reserves the space before
// the picture is decoded; anything else is a caller's mistake (a path where
// bytes belong, say) and would show as a broken picture.
PngSize png_size(std::string_view png, const char* what) {
  static constexpr std::string_view signature("\x89PNG\r\n\x1a\n", 8);
  if (png.size() < 33 || png.substr(0, 8) != signature || png.substr(12, 4) != "IHDR")
    throw std::invalid_argument(std::string("html_report: the ") + what + " is not PNG bytes");
  return {big_endian_32(png, 16), big_endian_32(png, 20)};
}

std::string image_tag(const std::string& png, const std::string& alt, const char* what) {
  const PngSize size = png_size(png, what);
  return fmt::format(R"(<img src="data:image/png;base64,{}" width="{}" height="{}" alt="{}">)", base64_encode(png),
                     size.width, size.height, html_escape(alt));
}

void append_figure(std::string& page, const std::string& png, const std::string& caption, const std::string& fallback,
                   const char* css_class, const char* what) {
  if (png.empty()) return;
  const std::string& text = caption.empty() ? fallback : caption;
  page += fmt::format("<figure class=\"{}\">{}<figcaption>{}</figcaption></figure>\n", css_class,
                      image_tag(png, text, what), html_escape(text));
}

// Decades the axis spans.
struct Axis {
  int low = 0, high = 1;
  double x(double log10_value) const { return plot_left + (log10_value - low) / (high - low) * plot_width; }
};

Axis histogram_axis(const LuminanceHistogram& histogram, double lwa, double lda,
                    const std::optional<LuminanceRange>& displayable) {
  double low = std::numeric_limits<double>::infinity();
  double high = -std::numeric_limits<double>::infinity();
  auto include = [&](double log10_value) {
    low = std::min(low, log10_value);
    high = std::max(high, log10_value);
  };
  const auto& counts = histogram.counts();
  auto first = std::find_if(counts.begin(), counts.end(), [](std::int64_t c) { return c > 0; });
  if (first != counts.end()) {
    auto last = std::find_if(counts.rbegin(), counts.rend(), [](std::int64_t c) { return c > 0; });
    include(histogram.bin_lower_log10(static_cast<std::size_t>(first - counts.begin())));
    include(histogram.bin_lower_log10(static_cast<std::size_t>(counts.rend() - last)));
  }
  for (double value : {lwa, lda})
    if (usable_luminance(value)) include(std::log10(value));
  if (displayable) {
    if (usable_luminance(displayable->low)) include(std::log10(displayable->low));
    if (usable_luminance(displayable->high)) include(std::log10(displayable->high));
  }
  const int min = histogram.log10_min(), max = histogram.log10_max();
  Axis axis;
  if (!std::isfinite(low)) {
    axis.low = std::clamp(-1, min, max - 1);
    axis.high = std::clamp(3, axis.low + 1, max);
    return axis;
  }
  // A value a rounding error off a whole decade must not add a decade.
  const double slack = 1e-9;
  axis.low = std::clamp(static_cast<int>(std::floor(std::clamp(low, double(min), double(max)) + slack)), min, max - 1);
  axis.high = std::clamp(static_cast<int>(std::ceil(std::clamp(high, double(min), double(max)) - slack)), min, max);
  if (axis.high <= axis.low) axis.high = axis.low + 1;
  return axis;
}

// A step of 1, 2 or 5 times a power of ten giving about four gridlines.
double nice_step(double top) {
  const double raw = top / 4.0;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  for (double factor : {1.0, 2.0, 5.0})
    if (factor * magnitude >= raw * (1.0 - 1e-9)) return factor * magnitude;
  return 10.0 * magnitude;
}

void append_marker(std::string& svg, const Axis& axis, double value, const char* name, const char* subscript,
                   const char* colour, double label_y) {
  if (!usable_luminance(value)) return;
  const double v = std::log10(value);
  if (v < axis.low || v > axis.high) return;
  const double x = axis.x(v);
  // Labels near the ends turn inwards so that they stay inside the figure.
  const char* anchor = x < plot_left + 60 ? "start" : x > plot_right - 60 ? "end" : "middle";
  svg += fmt::format(
      R"(<line class="marker marker-{0}" x1="{1:.2f}" y1="{2:.2f}" x2="{1:.2f}" y2="{3:.2f}" stroke="{4}" stroke-width="2"/>)"
      "\n",
      name, x, label_y + 4, plot_bottom, colour);
  svg +=
      fmt::format(R"(<text class="marker-label" x="{:.2f}" y="{:.2f}" text-anchor="{}" fill="{}">L<tspan class="sub" )"
                  R"(baseline-shift="sub">{}</tspan> {}</text>)"
                  "\n",
                  x, label_y, anchor, colour, subscript, html_escape(format_number(value)));
}

// The tone curve over the bars: display luminance on a log axis from the
// curve's lowest to its highest Ld, labelled at both ends on the right.
void append_tone_curve(std::string& svg, const Axis& axis, std::span<const std::pair<double, double>> curve) {
  const double low = std::log10(curve.front().second), high = std::log10(curve.back().second);
  if (!(high > low)) return;
  auto y_of = [&](double ld) { return plot_bottom - (std::log10(ld) - low) / (high - low) * plot_height; };
  std::string points;
  for (const auto& [lw, ld] : curve) {
    if (!usable_luminance(lw) || !usable_luminance(ld)) continue;
    const double v = std::log10(lw);
    if (v < axis.low || v > axis.high) continue;
    points += fmt::format("{}{:.2f},{:.2f}", points.empty() ? "" : " ", axis.x(v), y_of(ld));
  }
  svg += fmt::format(R"(<polyline class="tone-curve" points="{}" fill="none" stroke="{}" stroke-width="2"/>)"
                     "\n",
                     points, curve_colour);
  for (double ld : {curve.front().second, curve.back().second})
    svg += fmt::format(R"(<text class="curve-label" x="{:.2f}" y="{:.2f}" text-anchor="end" fill="{}">L<tspan )"
                       R"(class="sub" baseline-shift="sub">d</tspan> {} cd/m²</text>)"
                       "\n",
                       plot_right - 4, y_of(ld) + (ld == curve.front().second ? -4 : 14), curve_colour,
                       html_escape(format_number(ld)));
}

void append_histogram_section(std::string& page, const HtmlReportContent& content) {
  const LuminanceHistogram& histogram = *content.histogram;
  page += "<section class=\"histogram\">\n<h2>World luminance</h2>\n";
  page += histogram_svg(histogram, content.lwa, content.lda, content.displayable, content.tone_curve);
  page += "<ul class=\"legend\">\n";
  page += fmt::format(
      "<li><span class=\"key\" style=\"background:{}\"></span>share of the pixels per {} decade of luminance</li>\n",
      bar_colour, format_number(1.0 / histogram.bins_per_decade()));
  if (content.displayable)
    page += fmt::format(
        "<li><span class=\"key\" style=\"background:{}\"></span>displayable: {} to {} cd/m², from the first "
        "code above black to full scale</li>\n",
        band_colour, html_escape(format_number(content.displayable->low)),
        html_escape(format_number(content.displayable->high)));
  if (std::isfinite(content.lwa))
    page += fmt::format(
        "<li><span class=\"key line\" style=\"background:{}\"></span>L<sub>wa</sub> = {} cd/m², the world "
        "adaptation luminance</li>\n",
        lwa_colour, html_escape(format_number(content.lwa)));
  if (std::isfinite(content.lda))
    page += fmt::format(
        "<li><span class=\"key line\" style=\"background:{}\"></span>L<sub>da</sub> = {} cd/m², the viewer's "
        "adaptation on the display</li>\n",
        lda_colour, html_escape(format_number(content.lda)));
  if (!content.tone_curve.empty())
    page += fmt::format(
        "<li><span class=\"key line\" style=\"background:{}\"></span>the tone curve: display luminance from {} to "
        "{} cd/m² (log scale, bottom to top) for each world luminance</li>\n",
        curve_colour, html_escape(format_number(content.tone_curve.front().second)),
        html_escape(format_number(content.tone_curve.back().second)));
  page += "</ul>\n";

  std::vector<std::string> apart;
  auto count = [&](std::int64_t n, const std::string& what) {
    if (n > 0) apart.push_back(fmt::format("{} {}", n, what));
  };
  count(histogram.zero(), "at 0 cd/m²");
  count(histogram.below(), "below " + decade_label(histogram.log10_min()) + " cd/m²");
  count(histogram.above(), "at or above " + decade_label(histogram.log10_max()) + " cd/m²");
  count(histogram.invalid(), "non-finite or negative");
  if (!apart.empty()) {
    std::string text = "Pixels not in the bars: ";
    for (std::size_t i = 0; i < apart.size(); ++i) text += (i > 0 ? ", " : "") + apart[i];
    page += "<p class=\"note\">" + html_escape(text) + ".</p>\n";
  }
  page += "</section>\n";
}

void append_visibility_section(std::string& page, const HtmlReportContent& content) {
  if (content.visibility_png.empty() && content.visibility_figures.empty()) return;
  page += "<section class=\"visibility\">\n<h2>Visibility</h2>\n<div class=\"pictures\">\n";
  append_figure(page, content.visibility_png, content.visibility_caption, "Visibility map", "map", "visibility map");
  if (!content.visibility_figures.empty()) {
    page += "<table class=\"figures\">\n";
    for (const HtmlVisibilityFigure& figure : content.visibility_figures) {
      std::string swatch;
      if (figure.colour)
        swatch = fmt::format(R"(<span class="swatch" style="background:#{:02x}{:02x}{:02x}"></span>)", figure.colour->r,
                             figure.colour->g, figure.colour->b);
      page += fmt::format("<tr><td class=\"swatch-cell\">{}</td><td>{}</td><td class=\"number\">{}</td></tr>\n", swatch,
                          html_escape(figure.label), html_escape(format_percent(figure.fraction)));
    }
    page += "</table>\n";
  }
  page += "</div>\n</section>\n";
}

void append_renderings_section(std::string& page, const HtmlReportContent& content) {
  if (content.renderings.empty()) return;
  page += "<section class=\"renderings\">\n<h2>Other adaptation choices</h2>\n<div class=\"strip\">\n";
  for (std::size_t i = 0; i < content.renderings.size(); ++i) {
    const HtmlRendering& rendering = content.renderings[i];
    const std::string what = "rendering " + std::to_string(i + 1);
    page +=
        fmt::format("<figure{}>{}<figcaption>{}{}</figcaption></figure>\n", rendering.chosen ? " class=\"chosen\"" : "",
                    image_tag(rendering.png, rendering.caption, what.c_str()), html_escape(rendering.caption),
                    rendering.chosen ? " <span class=\"badge\">output</span>" : "");
  }
  page += "</div>\n</section>\n";
}

void append_parameters_section(std::string& page, const HtmlReportContent& content) {
  if (content.parameters.empty()) return;
  page += "<section class=\"parameters\">\n<h2>Parameters</h2>\n<table>\n";
  for (const auto& [key, value] : content.parameters)
    page += fmt::format("<tr><th scope=\"row\">{}</th><td>{}</td></tr>\n", html_escape(key), html_escape(value));
  page += "</table>\n</section>\n";
}

constexpr const char* style_sheet = R"css(
:root { color-scheme: light; }
body { margin: 0; background: #e9e9e9; color: #1c1c1c;
       font: 15px/1.45 system-ui, "DejaVu Sans", "Liberation Sans", Arial, sans-serif; }
main { max-width: 1180px; margin: 0 auto; padding: 18px 22px 32px; }
h1 { font-size: 1.45rem; margin: 0; overflow-wrap: anywhere; }
.subtitle { margin: 2px 0 14px; color: #555; }
h2 { font-size: 1.08rem; margin: 0 0 10px; }
section { background: #fff; border: 1px solid #d2d2d2; border-radius: 6px; padding: 14px 16px; margin: 0 0 14px; }
section.warnings { background: #fff5d6; border-color: #dfc064; }
section.warnings ul { margin: 0; padding-left: 20px; }
figure { margin: 0; min-width: 0; max-width: 100%; }
figure.display { overflow-x: auto; }
figure.display img { max-width: none; }
figcaption { font-size: 0.86rem; color: #444; margin-top: 4px; overflow-wrap: anywhere; }
img { display: block; max-width: 100%; height: auto; }
.pictures { display: flex; flex-wrap: wrap; gap: 18px; align-items: flex-start; }
.strip { display: flex; flex-wrap: wrap; gap: 12px; align-items: flex-start; }
.strip figure { padding: 5px; border: 2px solid transparent; border-radius: 5px; }
.strip figure.chosen { border-color: #d95f02; }
.badge { background: #d95f02; color: #fff; border-radius: 3px; padding: 0 5px; font-size: 0.78rem; }
svg.histogram { display: block; max-width: 100%; height: auto; }
svg.histogram text { font-size: 12px; fill: #333; }
svg.histogram text.marker-label { font-weight: 600; }
svg.histogram tspan.sub { font-size: 9px; }
.legend { list-style: none; margin: 8px 0 0; padding: 0; display: flex; flex-wrap: wrap; gap: 4px 22px;
          font-size: 0.88rem; }
.key { display: inline-block; width: 16px; height: 11px; margin-right: 6px; vertical-align: -1px; }
.key.line { width: 16px; height: 3px; vertical-align: 3px; }
.note { font-size: 0.86rem; color: #555; margin: 6px 0 0; }
table { border-collapse: collapse; }
th, td { text-align: left; vertical-align: top; padding: 3px 14px 3px 0; border-bottom: 1px solid #ececec; }
th { font-weight: 600; white-space: nowrap; }
td { overflow-wrap: anywhere; }
td.number { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
td.swatch-cell { padding-right: 6px; }
.swatch { display: inline-block; width: 16px; height: 16px; border: 1px solid rgba(0, 0, 0, 0.35);
          vertical-align: -3px; }
footer { color: #666; font-size: 0.8rem; }
)css";

}  // namespace

LuminanceRange displayable_world_range(double n, const DisplayEncoding& encoding) {
  if (!(n > 0.0) || !std::isfinite(n)) throw std::invalid_argument("displayable_world_range: n must be positive");
  // Validates bits and gamma the way every display path does.
  const DisplayQuantiser quantiser(encoding.transfer, encoding.bits);
  double first_step = encoding.transfer.decode(0.5 / quantiser.max_code());
  // HLG codes hold the scene signal; a grey's display light is its OOTF, Es^gamma.
  if (encoding.transfer.kind == TransferFunction::Kind::hlg)
    first_step = std::pow(first_step, encoding.transfer.hlg_system_gamma());
  return {first_step / n, 1.0 / n};
}

std::string html_escape(std::string_view bytes) {
  // A page must be valid UTF-8 (its meta charset says so); names from files need not be.
  const std::string text = valid_utf8(bytes);
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// By hand: a dozen lines, and none of the libraries the project already
// links (libpng, OpenEXR, nlohmann::json, fmt ...) offers base64.
std::string base64_encode(std::string_view bytes) {
  static constexpr char alphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::size_t left = std::min<std::size_t>(3, bytes.size() - i);
    std::uint32_t group = 0;
    for (std::size_t j = 0; j < 3; ++j)
      group = (group << 8) | (j < left ? static_cast<unsigned char>(bytes[i + j]) : 0u);
    for (std::size_t j = 0; j < 4; ++j) out += j <= left ? alphabet[(group >> (18 - 6 * j)) & 0x3f] : '=';
  }
  return out;
}

std::string histogram_svg(const LuminanceHistogram& histogram, double lwa, double lda,
                          const std::optional<LuminanceRange>& displayable,
                          std::span<const std::pair<double, double>> tone_curve) {
  const Axis axis = histogram_axis(histogram, lwa, lda, displayable);
  std::string svg = fmt::format(
      R"(<svg class="histogram" xmlns="http://www.w3.org/2000/svg" viewBox="0 0 {0:.0f} {1:.0f}" width="{0:.0f}" )"
      R"(height="{1:.0f}" role="img" aria-label="Histogram of world luminance, log scale, cd/m²">)"
      "\n",
      svg_width, svg_height);
  svg += fmt::format(R"(<rect class="plot" x="{:.2f}" y="{:.2f}" width="{:.2f}" height="{:.2f}" fill="#fafafa"/>)"
                     "\n",
                     plot_left, plot_top, plot_width, plot_height);

  if (displayable && usable_luminance(displayable->low) && usable_luminance(displayable->high)) {
    const double from = std::max<double>(std::log10(displayable->low), axis.low);
    const double to = std::min<double>(std::log10(displayable->high), axis.high);
    if (from < to)
      svg += fmt::format(R"(<rect class="displayable" x="{:.2f}" y="{:.2f}" width="{:.2f}" height="{:.2f}" fill="{}"/>)"
                         "\n",
                         axis.x(from), plot_top, axis.x(to) - axis.x(from), plot_height, band_colour);
  }

  // Bars as shares of every pixel, zeros and invalid ones included, so that
  // the bars of a picture with many empty pixels look as small as they are.
  const std::int64_t total = histogram.total();
  const auto& counts = histogram.counts();
  const std::int64_t tallest = counts.empty() ? 0 : *std::max_element(counts.begin(), counts.end());
  double top = 1.0;
  double step = 0.25;
  if (total > 0 && tallest > 0) {
    const double share = static_cast<double>(tallest) / static_cast<double>(total);
    step = nice_step(share);
    top = std::ceil(share / step * (1.0 - 1e-9)) * step;
  }
  auto y_of = [&](double share) { return plot_bottom - share / top * plot_height; };
  const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step * 100.0) + 1e-9)));
  for (int k = 0; k * step <= top * (1.0 + 1e-9); ++k) {
    const double y = y_of(k * step);
    svg += fmt::format(R"(<g class="grid"><line x1="{0:.2f}" y1="{1:.2f}" x2="{2:.2f}" y2="{1:.2f}" stroke="#dddddd"/>)"
                       R"(<text x="{3:.2f}" y="{4:.2f}" text-anchor="end">{5:.{6}f}%</text></g>)"
                       "\n",
                       plot_left, y, plot_right, plot_left - 6, y + 4, 100.0 * k * step, decimals);
  }

  if (total > 0) {
    svg += fmt::format(R"(<g class="bars" fill="{}" shape-rendering="crispEdges">)"
                       "\n",
                       bar_colour);
    for (std::size_t bin = 0; bin < counts.size(); ++bin) {
      if (counts[bin] == 0) continue;
      const double from = histogram.bin_lower_log10(bin), to = histogram.bin_lower_log10(bin + 1);
      if (from < axis.low - 1e-9 || to > axis.high + 1e-9) continue;
      const double share = static_cast<double>(counts[bin]) / static_cast<double>(total);
      const double y = y_of(share);
      svg += fmt::format(R"(<rect x="{:.2f}" y="{:.2f}" width="{:.2f}" height="{:.2f}"/>)"
                         "\n",
                         axis.x(from), y, axis.x(to) - axis.x(from), plot_bottom - y);
    }
    svg += "</g>\n";
  }

  for (int k = axis.low; k <= axis.high; ++k) {
    const double x = axis.x(k);
    svg += fmt::format(
        R"(<g class="tick" data-log10="{0}"><line x1="{1:.2f}" y1="{2:.2f}" x2="{1:.2f}" y2="{3:.2f}" stroke="#555555"/>)"
        R"(<text x="{1:.2f}" y="{4:.2f}" text-anchor="middle">{5}</text></g>)"
        "\n",
        k, x, plot_bottom, plot_bottom + 6, plot_bottom + 20, decade_label(k));
  }
  svg += fmt::format(R"(<line class="axis" x1="{:.2f}" y1="{:.2f}" x2="{:.2f}" y2="{:.2f}" stroke="#555555"/>)"
                     "\n",
                     plot_left, plot_bottom, plot_right, plot_bottom);
  svg += fmt::format(R"(<text class="axis-title" x="{:.2f}" y="{:.2f}" text-anchor="middle">luminance, cd/m²</text>)"
                     "\n",
                     (plot_left + plot_right) / 2, plot_bottom + 42);

  if (!tone_curve.empty()) append_tone_curve(svg, axis, tone_curve);
  append_marker(svg, axis, lwa, "lwa", "wa", lwa_colour, 14);
  append_marker(svg, axis, lda, "lda", "da", lda_colour, 30);
  svg += "</svg>\n";
  return svg;
}

std::string html_page_head(std::string_view title, std::string_view css) {
  std::string page;
  page += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  page += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
  // Everything is in the page; the policy makes the browser refuse any fetch,
  // so a page that still looks right is self-contained.
  page +=
      "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; img-src data:; "
      "style-src 'unsafe-inline'\">\n";
  page += "<title>" + html_escape(title) + " – wardtone</title>\n";
  page += "<style>" + std::string(css) + "</style>\n</head>\n<body>\n";
  return page;
}

std::string html_report(const HtmlReportContent& content) {
  const std::string title = content.title.empty() ? std::string("wardtone report") : content.title;
  std::string page = html_page_head(title, style_sheet) + "<main>\n";
  page += "<header><h1>" + html_escape(title) + "</h1>\n";
  // The operators' own sentences, written without markup: not escaped, so
  // that their apostrophes stay as the page has always had them.
  page += "<p class=\"subtitle\">" + content.subtitle + "</p></header>\n";

  if (!content.warnings.empty()) {
    page += "<section class=\"warnings\">\n<h2>Warnings</h2>\n<ul>\n";
    for (const std::string& warning : content.warnings) page += "<li>" + html_escape(warning) + "</li>\n";
    page += "</ul>\n</section>\n";
  }

  if (!content.display_png.empty() || !content.falsecolor_png.empty()) {
    page += "<section class=\"images\">\n<h2>Pictures</h2>\n<div class=\"pictures\">\n";
    append_figure(page, content.display_png, content.display_caption, "Display image", "display", "display image");
    append_figure(page, content.falsecolor_png, content.falsecolor_caption, "False colour", "falsecolor",
                  "false-colour image");
    page += "</div>\n</section>\n";
  }

  if (content.histogram != nullptr) append_histogram_section(page, content);
  append_parameters_section(page, content);
  append_visibility_section(page, content);
  append_renderings_section(page, content);

  page += fmt::format("<footer>wardtone {}</footer>\n</main>\n</body>\n</html>\n", version_string);
  return page;
}

}  // namespace wardtone
