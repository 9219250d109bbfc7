// SPDX-License-Identifier: MIT
// Writes docs/adaptation_step.svg: the response of the temporal models to a
// step from 5000 to 5 cd/m² (entering a tunnel) beside CIE 88:2004's
// adaptation curve, from the library's own model code. The SVG is written
// by hand: one figure does not justify a plotting library, and Debian has
// none for C++ that makes a self-contained SVG.
#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "wardtone/core/temporal_adaptation.hpp"
#include "wardtone/core/ward.hpp"

namespace {

using namespace wardtone;

constexpr double outside = 5000.0, inside = 5.0, lda = 50.0;
constexpr double fps = 25.0, seconds = 20.0;
constexpr double left = 70, right = 610, top = 30, bottom = 330;

double x_of(double t) { return left + (right - left) * t / seconds; }
// Log scale from 1 to 10^4 cd/m².
double y_of(double luminance) {
  const double decades = std::log10(std::max(luminance, 1.0)) / 4.0;
  return bottom - (bottom - top) * std::min(decades, 1.0);
}

// The steady adaptation whose Ward factor equals m: the level the display
// behaves as if the viewer were adapted to.
double equivalent_adaptation(double m) {
  const double base = (1.219 + std::pow(lda, 0.4)) * std::pow(m, -0.4) - 1.219;
  return base > 0.0 ? std::pow(base, 2.5) : 0.0;
}

std::string polyline(const std::vector<std::pair<double, double>>& points, const char* colour, const char* dash) {
  std::string text = fmt::format(R"~(<polyline fill="none" stroke="{}" stroke-width="2" stroke-dasharray="{}" points=")~",
                                 colour, dash);
  for (const auto& [t, l] : points) text += fmt::format("{:.1f},{:.1f} ", x_of(t), y_of(l));
  return text + "\"/>\n";
}

}  // namespace

int main(int argc, char** argv) {
  const std::string path = argc > 1 ? argv[1] : "docs/adaptation_step.svg";
  std::vector<FrameTarget> targets;
  for (int k = 0; k <= static_cast<int>(seconds * fps); ++k) targets.push_back({k / fps, k == 0 ? outside : inside, {}});
  TemporalSettings pattanaik;
  TemporalSettings rate;
  rate.model = TemporalModel::rate;
  const auto a = adapt_over_time(targets, pattanaik);
  const auto b = adapt_over_time(targets, rate);
  std::vector<std::pair<double, double>> neural, equivalent, stops, cie;
  for (std::size_t k = 0; k < targets.size(); ++k) {
    const double t = targets[k].time;
    neural.emplace_back(t, a[k].cones.adaptation);
    equivalent.emplace_back(t, equivalent_adaptation(ward_multiplier(a[k].cones.adaptation, lda) * a[k].cone_sensitivity));
    stops.emplace_back(t, b[k].cones.adaptation);
    // CIE 88:2004: L(t) = L(0) (1.9 + t)^-1.4, with L(0) the outside level.
    cie.emplace_back(t, outside * std::pow(1.9 + t, -1.4));
  }
  std::string svg = fmt::format(
      R"~(<svg xmlns="http://www.w3.org/2000/svg" width="640" height="400" viewBox="0 0 640 400" font-family="sans-serif" font-size="12">
<rect width="640" height="400" fill="white"/>
<text x="340" y="18" text-anchor="middle" font-size="14">Entering a tunnel: 5000 to 5 cd/m² at t = 0, 25 fps</text>
<line x1="{0}" y1="{2}" x2="{1}" y2="{2}" stroke="black"/><line x1="{0}" y1="{3}" x2="{0}" y2="{2}" stroke="black"/>
)~",
      left, right, bottom, top);
  for (int decade = 0; decade <= 4; ++decade) {
    const double y = y_of(std::pow(10.0, decade));
    svg += fmt::format(R"~(<line x1="{}" y1="{:.1f}" x2="{}" y2="{:.1f}" stroke="#ddd"/><text x="{}" y="{:.1f}" text-anchor="end">10^{}</text>)~"
                       "\n",
                       left, y, right, y, left - 6, y + 4, decade);
  }
  for (int t = 0; t <= 20; t += 5)
    svg += fmt::format(R"~(<text x="{:.1f}" y="{}" text-anchor="middle">{} s</text>)~"
                       "\n",
                       x_of(t), bottom + 18, t);
  svg += fmt::format(R"~(<text x="20" y="{}" transform="rotate(-90 20 {})" text-anchor="middle">cd/m²</text>)~"
                     "\n",
                     (top + bottom) / 2, (top + bottom) / 2);
  svg += polyline(neural, "#1f77b4", "none");
  svg += polyline(equivalent, "#2ca02c", "none");
  svg += polyline(stops, "#ff7f0e", "6 3");
  svg += polyline(cie, "black", "2 3");
  const char* legend[][2] = {{"#1f77b4", "pattanaik: neural adaptation A (cones)"},
                             {"#2ca02c", "pattanaik: level with the same m (bleaching)"},
                             {"#ff7f0e", "rate: 1 stop/s darkening (default)"},
                             {"black", "CIE 88:2004 L(t) = 5000 (1.9 + t)^-1.4"}};
  for (int i = 0; i < 4; ++i)
    svg += fmt::format(R"~(<line x1="330" y1="{0}" x2="360" y2="{0}" stroke="{1}" stroke-width="2"/><text x="366" y="{2}">{3}</text>)~"
                       "\n",
                       60 + 18 * i, legend[i][0], 64 + 18 * i, legend[i][1]);
  svg += "</svg>\n";
  std::ofstream file(path);
  file << svg;
  if (!file) {
    std::fprintf(stderr, "plot_adaptation: cannot write %s\n", path.c_str());
    return 1;
  }
  return 0;
}
