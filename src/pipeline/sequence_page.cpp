// SPDX-License-Identifier: MIT
#include "wardtone/pipeline/sequence_page.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include "pipeline/html_report.hpp"
#include "wardtone/version.hpp"

namespace wardtone {
namespace {

constexpr double plot_width = 760.0, panel_height = 200.0;
constexpr double margin_left = 64.0, margin_right = 16.0, margin_top = 22.0, margin_bottom = 34.0;

constexpr const char* style_sheet = R"css(
:root { color-scheme: light; }
body { margin: 0; background: #e9e9e9; color: #1c1c1c;
       font: 15px/1.45 system-ui, "DejaVu Sans", "Liberation Sans", Arial, sans-serif; }
main { max-width: 1100px; margin: 0 auto; padding: 24px; }
section { background: #fff; border-radius: 6px; padding: 16px 20px; margin: 16px 0; }
h1 { font-size: 1.5em; margin: 0 0 4px; } h2 { font-size: 1.15em; margin: 0 0 12px; }
svg { max-width: 100%; height: auto; }
svg text { font-size: 12px; fill: #333; }
.axis { stroke: #555; stroke-width: 1; } .grid { stroke: #ddd; stroke-width: 1; }
polyline { fill: none; stroke-width: 2; stroke-linejoin: round; }
.target { stroke: #888; stroke-dasharray: 5 4; } .adapted { stroke: #d9480f; } .n { stroke: #1864ab; }
.strip { display: flex; flex-wrap: wrap; gap: 8px; }
.strip figure { margin: 0; font-size: 12px; text-align: center; }
.strip img { display: block; max-height: 120px; image-rendering: auto; background: #000; }
table { border-collapse: collapse; font-variant-numeric: tabular-nums; font-size: 13px; }
th, td { padding: 2px 10px; text-align: right; border-bottom: 1px solid #eee; }
th:first-child, td:first-child { text-align: left; }
footer { color: #666; font-size: 12px; text-align: center; }
)css";

// Whole decades that hold every value, at least one decade wide.
std::pair<double, double> decade_span(const std::vector<double>& logs) {
  double low = std::numeric_limits<double>::infinity(), high = -low;
  for (double value : logs) {
    if (!std::isfinite(value)) continue;
    low = std::min(low, value);
    high = std::max(high, value);
  }
  if (!std::isfinite(low)) return {0.0, 1.0};
  low = std::floor(low);
  high = std::max(std::ceil(high), low + 1.0);
  return {low, high};
}

// A step of 1, 2 or 5 times a power of ten that gives about six ticks.
double time_step(double span) {
  const double rough = span / 6.0;
  const double power = std::pow(10.0, std::floor(std::log10(rough)));
  for (double multiple : {1.0, 2.0, 5.0})
    if (multiple * power >= rough) return multiple * power;
  return 10.0 * power;
}

// One panel: a log10 y axis over `series` (their values are logs already),
// time on x.
void append_panel(std::string& svg, double top, const std::string& y_label, const std::vector<double>& times,
                  const std::vector<std::pair<std::string, std::vector<double>>>& series) {
  std::vector<double> all;
  for (const auto& [name, values] : series) all.insert(all.end(), values.begin(), values.end());
  // Not a structured binding: Clang 14 cannot capture one in the lambdas.
  const std::pair<double, double> span = decade_span(all);
  const double low = span.first, high = span.second;
  const double end_time = times.empty() || times.back() <= 0.0 ? 1.0 : times.back();
  const double inner_width = plot_width - margin_left - margin_right;
  const double inner_height = panel_height - margin_top - margin_bottom;
  const auto x_of = [&](double time) { return margin_left + inner_width * time / end_time; };
  const auto y_of = [&](double log_value) { return top + margin_top + inner_height * (high - log_value) / (high - low); };

  for (double decade = low; decade <= high + 0.5; decade += 1.0) {
    const double y = y_of(decade);
    svg += fmt::format("<line class=\"grid\" x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\"/>\n", margin_left,
                       y, plot_width - margin_right, y);
    svg += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"end\">1e{}</text>\n", margin_left - 6.0,
                       y + 4.0, static_cast<int>(decade));
  }
  const double step = time_step(end_time);
  const double bottom = top + panel_height - margin_bottom;
  for (double time = 0.0; time <= end_time * (1.0 + 1e-9); time += step)
    svg += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"middle\">{:g}</text>\n", x_of(time),
                       bottom + 16.0, time);
  svg += fmt::format("<line class=\"axis\" x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{2:.1f}\" y2=\"{1:.1f}\"/>\n",
                     margin_left, bottom, plot_width - margin_right);
  svg += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\">{}</text>\n", margin_left, top + 14.0, html_escape(y_label));
  svg += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"end\">time, s</text>\n",
                     plot_width - margin_right, bottom + 30.0);
  for (const auto& [name, values] : series) {
    svg += "<polyline class=\"" + name + "\" points=\"";
    for (std::size_t k = 0; k < values.size(); ++k)
      if (std::isfinite(values[k])) svg += fmt::format("{:.2f},{:.2f} ", x_of(times[k]), y_of(values[k]));
    if (svg.back() == ' ') svg.pop_back();
    svg += "\"/>\n";
  }
}

}  // namespace

std::vector<std::size_t> filmstrip_indices(std::size_t frame_count) {
  std::vector<std::size_t> indices;
  if (frame_count <= filmstrip_frames) {
    for (std::size_t k = 0; k < frame_count; ++k) indices.push_back(k);
    return indices;
  }
  for (std::size_t i = 0; i < filmstrip_frames; ++i)
    indices.push_back((i * (frame_count - 1) + (filmstrip_frames - 1) / 2) / (filmstrip_frames - 1));
  return indices;
}

std::string sequence_plot_svg(const std::vector<SequencePageFrame>& frames) {
  std::vector<double> times, target, adapted, n;
  for (const SequencePageFrame& frame : frames) {
    times.push_back(frame.time);
    target.push_back(std::log10(frame.target));
    adapted.push_back(std::log10(frame.adapted));
    n.push_back(std::log10(frame.n));
  }
  std::string svg = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 {:.0f} {:.0f}\" width=\"{:.0f}\" height=\"{:.0f}\" "
      "role=\"img\" aria-label=\"adaptation over time\">\n",
      plot_width, 2.0 * panel_height, plot_width, 2.0 * panel_height);
  append_panel(svg, 0.0, "cd/m²: the frame's target (dashed) and the viewer's adapted state", times,
               {{"target", target}, {"adapted", adapted}});
  append_panel(svg, panel_height, "n: display value per cd/m² of the scene", times, {{"n", n}});
  svg += "</svg>\n";
  return svg;
}

std::string sequence_page(const SequencePageContent& content) {
  std::string page = html_page_head(content.title, style_sheet) + "<main>\n";
  page += "<header><h1>" + html_escape(content.title) + "</h1>\n";
  page += fmt::format("<p>{} frames at {:g} frames a second, temporal adaptation: {}</p></header>\n",
                      content.frames.size(), content.fps, html_escape(content.temporal));
  page += "<section>\n<h2>Adaptation over time</h2>\n" + sequence_plot_svg(content.frames) + "</section>\n";

  page += "<section>\n<h2>Frames</h2>\n<div class=\"strip\">\n";
  for (const SequencePageFrame& frame : content.frames) {
    if (frame.thumbnail_png.empty()) continue;
    page += fmt::format(
        "<figure><img src=\"data:image/png;base64,{}\" alt=\"frame {}\"><figcaption>{} · {:.2f} s</figcaption>"
        "</figure>\n",
        base64_encode(frame.thumbnail_png), frame.number, frame.number, frame.time);
  }
  page += "</div>\n</section>\n";

  page += "<section>\n<h2>Every frame</h2>\n<table>\n<thead><tr><th>frame</th><th>time, s</th><th>target, cd/m²</th>"
          "<th>adapted, cd/m²</th><th>m</th><th>n</th><th>clipped</th><th>output</th></tr></thead>\n<tbody>\n";
  for (const SequencePageFrame& frame : content.frames)
    page += fmt::format(
        "<tr><td>{}</td><td>{:.3f}</td><td>{:.5g}</td><td>{:.5g}</td><td>{:.5g}</td><td>{:.5g}</td><td>{:.2f} %</td>"
        "<td>{}</td></tr>\n",
        frame.number, frame.time, frame.target, frame.adapted, frame.m, frame.n, 100.0 * frame.clipped_fraction,
        html_escape(frame.output));
  page += "</tbody>\n</table>\n</section>\n";
  page += fmt::format("<footer>wardtone {}</footer>\n</main>\n</body>\n</html>\n", version_string);
  return page;
}

}  // namespace wardtone
