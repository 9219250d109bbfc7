// SPDX-License-Identifier: MIT
// Writes the project's sample picture: a daylit office in absolute units.
// The scene is procedural (no renderer needed) but its luminances are those
// of a real room on a clear day, from 0.1 cd/m² in the shadow under the desk
// to 10^5 cd/m² on the sun disc, and it carries a visibility chart: six
// patches a decade apart, 0.1 to 10^4 cd/m², each with a target whose step is
// twice Blackwell's threshold at the patch luminance.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <vector>

#include "wardtone/core/color.hpp"
#include "wardtone/core/ward.hpp"
#include "wardtone/formats/radiance.hpp"
#include "wardtone/io/output_file.hpp"
#include "wardtone/version.hpp"

namespace {

using wardtone::Vec3;

constexpr int width = 384;
constexpr int height = 256;
constexpr double radiance_efficacy = 179.0;  // lm/W: Radiance's WHTEFFICACY

// Relative colours, scaled below so that their luminance is exactly 1.
constexpr Vec3 warm_white{1.00, 0.93, 0.82};
constexpr Vec3 sky_blue{0.62, 0.80, 1.00};
constexpr Vec3 sunlight{1.00, 0.95, 0.86};
constexpr Vec3 oak{0.78, 0.56, 0.36};
constexpr Vec3 grey{1.0, 1.0, 1.0};

struct Rect {
  int x0, y0, x1, y1;
  bool contains(int x, int y) const { return x >= x0 && x < x1 && y >= y0 && y < y1; }
};

constexpr Rect window_glass{214, 26, 350, 128};
constexpr Rect window_frame{208, 20, 356, 134};
constexpr Rect chart{18, 44, 186, 104};
constexpr Rect desk{20, 150, 170, 162};
constexpr int floor_row = 176;

// Deterministic texture so that the sample is the same on every machine.
double grain(int x, int y) {
  unsigned h = static_cast<unsigned>(x) * 73856093u ^ static_cast<unsigned>(y) * 19349663u;
  h = (h ^ (h >> 13)) * 1274126177u;
  return 1.0 + 0.03 * (static_cast<double>(h & 0xFFFF) / 65535.0 - 0.5);
}

double chart_luminance(int x, int y) {
  const int patch_width = (chart.x1 - chart.x0) / 6;
  const int patch = std::min(5, (x - chart.x0) / patch_width);
  const double level = std::pow(10.0, patch - 1);  // 0.1 ... 10000 cd/m²
  const int centre_x = chart.x0 + patch * patch_width + patch_width / 2;
  const int centre_y = (chart.y0 + chart.y1) / 2;
  const bool target = std::abs(x - centre_x) < 6 && std::abs(y - centre_y) < 6;
  return target ? level + 2.0 * wardtone::blackwell_threshold(level) : level;
}

// Luminance (cd/m²) and colour of one pixel.
std::pair<double, Vec3> scene(int x, int y) {
  const double sun_distance = std::hypot(x - 318.0, y - 52.0);
  if (window_glass.contains(x, y)) {
    if (sun_distance <= 3.5) return {1.0e5, sunlight};
    double t = static_cast<double>(y - window_glass.y0) / (window_glass.y1 - window_glass.y0);
    double aureole = 6000.0 * std::exp(-sun_distance / 12.0);
    return {8000.0 - 5000.0 * t + aureole, sky_blue};
  }
  if (window_frame.contains(x, y)) return {12.0 * grain(x, y), warm_white};
  if (chart.contains(x, y)) return {chart_luminance(x, y), grey};
  if (desk.contains(x, y)) return {45.0 * grain(x, y), oak};
  if (y >= desk.y1 && y < floor_row + 40 && x >= desk.x0 + 6 && x < desk.x1 - 6) {
    // The shadow under the desk deepens towards the wall.
    double depth = std::clamp((floor_row + 40.0 - y) / 54.0, 0.0, 1.0);
    return {0.1 + 4.0 * (1.0 - depth) * (1.0 - depth) * grain(x, y), oak};
  }
  if (y >= floor_row) {
    // The sun patch on the floor, the window's shape thrown down and sideways.
    double u = (x - 150.0 - 0.9 * (y - floor_row)) / 150.0;
    double v = (y - floor_row) / 70.0;
    bool sunlit = u >= 0.0 && u <= 1.0 && v >= 0.05 && v <= 0.95;
    double base = 25.0 + 30.0 * v;
    return {(sunlit ? 2500.0 : base) * grain(x, y), oak};
  }
  // Walls: brighter near the window, darker in the left corner.
  double falloff = std::exp(-std::hypot(x - 282.0, y - 77.0) / 170.0);
  return {(8.0 + 140.0 * falloff) * grain(x, y), warm_white};
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: wardtone_make_sample OUTPUT.hdr\n");
    return 2;
  }
  try {
    const Vec3 weights = *wardtone::luminance_weights(wardtone::radiance_primaries);
    wardtone::OutputFile output(argv[1]);
    wardtone::radiance::WriterSettings settings;
    settings.width = width;
    settings.height = height;
    settings.header_lines = {std::string("SOFTWARE=wardtone_make_sample ") + wardtone::version_string,
                             "VIEW= -vtv -vp 0 0 1.2 -vd 0 1 0 -vu 0 0 1 -vh 60 -vv 40"};
    auto writer = wardtone::radiance::make_writer(output, settings);
    std::vector<float> row(width * 3);
    for (int y = 0; y < height; ++y) {
      for (int x = 0; x < width; ++x) {
        auto [luminance, colour] = scene(x, y);
        double colour_luminance = weights[0] * colour[0] + weights[1] * colour[1] + weights[2] * colour[2];
        for (int c = 0; c < 3; ++c)
          row[3 * x + c] = static_cast<float>(luminance / radiance_efficacy * colour[c] / colour_luminance);
      }
      writer->write_row(std::as_bytes(std::span(row)));
    }
    writer->finish();
    output.commit();
  } catch (const std::exception& error) {
    std::fprintf(stderr, "wardtone_make_sample: error: %s\n", error.what());
    return 1;
  }
  return 0;
}
