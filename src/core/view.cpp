// SPDX-License-Identifier: MIT
#include "wardtone/core/view.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <numbers>
#include <sstream>
#include <vector>

namespace wardtone {
namespace {

double radians(double degrees) { return degrees * std::numbers::pi / 180.0; }

Vec3 normalised(const Vec3& v) {
  double length = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  return {v[0] / length, v[1] / length, v[2] / length};
}

}  // namespace

View default_view(std::int64_t width, std::int64_t height, double pixel_aspect) {
  View view;
  view.horizontal_degrees = 40.0;
  // Same focal length vertically: tan(v/2) = tan(h/2) * height / width.
  double ratio = static_cast<double>(height) * pixel_aspect / static_cast<double>(width);
  view.vertical_degrees = 2.0 * std::atan(std::tan(radians(20.0)) * ratio) * 180.0 / std::numbers::pi;
  return view;
}

View radiance_default_view() {
  View view;
  view.type = View::Type::perspective;
  view.horizontal_degrees = 45.0;
  view.vertical_degrees = 45.0;
  return view;
}

namespace {

// Radiance's FTINY: setview() compares angles with this slack.
constexpr double view_tiny = 1e-6;

// The limits of one view type (Radiance's setview()): angles (or a parallel
// view's sizes) must exceed view_tiny and stay below `below` (strictly) or
// up to `up_to` (inclusive).
struct AngleLimit {
  double limit;
  bool inclusive;
};

std::pair<AngleLimit, AngleLimit> angle_limits(View::Type type) {
  constexpr double unbounded = std::numeric_limits<double>::max();
  switch (type) {
    case View::Type::perspective: return {{180.0 - view_tiny, false}, {180.0 - view_tiny, false}};
    case View::Type::parallel: return {{unbounded, true}, {unbounded, true}};
    case View::Type::angular_fisheye: return {{360.0 + view_tiny, true}, {360.0 + view_tiny, true}};
    case View::Type::hemispherical_fisheye: return {{180.0 + view_tiny, true}, {180.0 + view_tiny, true}};
    case View::Type::planisphere: return {{360.0 - view_tiny, false}, {360.0 - view_tiny, false}};
    case View::Type::cylindrical: return {{360.0 + view_tiny, true}, {180.0 - view_tiny, false}};
  }
  return {{180.0 - view_tiny, false}, {180.0 - view_tiny, false}};
}

bool within(double value, const AngleLimit& limit) {
  // Written so that NaN fails every test.
  if (!(value > view_tiny)) return false;
  return limit.inclusive ? value <= limit.limit : value < limit.limit;
}

std::string limit_text(View::Type type, const AngleLimit& limit) {
  if (type == View::Type::parallel) return "a positive finite size";
  return fmt::format("above 0 and {} {:g} degrees", limit.inclusive ? "at most" : "below",
                     limit.inclusive ? limit.limit - view_tiny : limit.limit + view_tiny);
}

}  // namespace

View parse_radiance_view(const std::string& options, const View& base, std::vector<std::string>* problems) {
  View view = base;
  std::istringstream stream(options);
  std::vector<std::string> words;
  for (std::string word; stream >> word;) words.push_back(word);
  auto complain = [problems](std::string line) {
    if (problems != nullptr) problems->push_back(std::move(line));
  };
  // The text each numeric option last had, for the messages.
  std::string horizontal_text, vertical_text, shift_text, lift_text;
  auto number_after = [&](std::size_t& i, double& target, std::string& text) {
    if (i + 1 < words.size()) {
      try {
        target = std::stod(words[i + 1]);
        text = words[i + 1];
        ++i;
      } catch (const std::exception&) {
        // A malformed number leaves the option as it was, as Radiance does.
        complain(fmt::format("VIEW {} {}: not a number (within double range); ignored", words[i], words[i + 1]));
      }
    }
  };
  for (std::size_t i = 0; i < words.size(); ++i) {
    const std::string& word = words[i];
    if (word.size() == 4 && word.rfind("-vt", 0) == 0) {
      switch (word[3]) {
        case 'v': view.type = View::Type::perspective; break;
        case 'l': view.type = View::Type::parallel; break;
        case 'a': view.type = View::Type::angular_fisheye; break;
        case 'h': view.type = View::Type::hemispherical_fisheye; break;
        case 's': view.type = View::Type::planisphere; break;
        case 'c': view.type = View::Type::cylindrical; break;
        default: break;
      }
    } else if (word == "-vh") {
      number_after(i, view.horizontal_degrees, horizontal_text);
    } else if (word == "-vv") {
      number_after(i, view.vertical_degrees, vertical_text);
    } else if (word == "-vs") {
      number_after(i, view.shift, shift_text);
    } else if (word == "-vl") {
      number_after(i, view.lift, lift_text);
    }
  }
  // Checked against the final type, since a later -vt changes the limits.
  const auto [horizontal_limit, vertical_limit] = angle_limits(view.type);
  const std::string type_name = to_string(view.type);
  auto check_angle = [&](double& value, double fallback, const AngleLimit& limit, const char* option,
                         const std::string& text) {
    if (within(value, limit)) return;
    complain(fmt::format("VIEW {} {}: a {} view needs {}; ignored, {} {:g} is used", option,
                         text.empty() ? fmt::format("{}", value) : text, type_name, limit_text(view.type, limit),
                         option, fallback));
    value = fallback;
  };
  check_angle(view.horizontal_degrees, base.horizontal_degrees, horizontal_limit, "-vh", horizontal_text);
  check_angle(view.vertical_degrees, base.vertical_degrees, vertical_limit, "-vv", vertical_text);
  auto check_shift = [&](double& value, double fallback, const char* option, const std::string& text) {
    if (value >= -max_view_shift && value <= max_view_shift) return;
    complain(fmt::format("VIEW {} {}: a shift must lie within +-{:g} picture sizes; ignored, {} {:g} is used",
                         option, text.empty() ? fmt::format("{}", value) : text, max_view_shift, option, fallback));
    value = fallback;
  };
  check_shift(view.shift, base.shift, "-vs", shift_text);
  check_shift(view.lift, base.lift, "-vl", lift_text);
  return view;
}

// Radiance's viewray(), reduced to the canonical frame.
std::optional<Vec3> view_ray(const View& view, std::int64_t width, std::int64_t height, double x, double y) {
  const double u = (x + 0.5) / static_cast<double>(width) + view.shift - 0.5;
  const double v = 1.0 - (y + 0.5) / static_cast<double>(height) + view.lift - 0.5;
  const double h = radians(view.horizontal_degrees);
  const double w = radians(view.vertical_degrees);
  // A fisheye picture shows its field inside the ellipse inscribed in the
  // frame; Radiance would map the corners to rays behind the camera, but a
  // photograph is black there.
  const bool fisheye = view.type == View::Type::angular_fisheye || view.type == View::Type::hemispherical_fisheye;
  if (fisheye && u * u + v * v > 0.25) return std::nullopt;
  switch (view.type) {
    case View::Type::perspective:
      return normalised({u * 2.0 * std::tan(h / 2.0), v * 2.0 * std::tan(w / 2.0), 1.0});
    case View::Type::parallel:
      return Vec3{0.0, 0.0, 1.0};
    case View::Type::angular_fisheye: {
      // The distance from the centre is proportional to the angle off axis.
      double px = u * h / std::numbers::pi, py = v * w / std::numbers::pi;
      double r = std::hypot(px, py);
      if (r > 1.0) return std::nullopt;
      if (r == 0.0) return Vec3{0.0, 0.0, 1.0};
      double z = std::cos(std::numbers::pi * r);
      double s = std::sqrt(std::max(0.0, 1.0 - z * z)) / r;
      return Vec3{px * s, py * s, z};
    }
    case View::Type::hemispherical_fisheye: {
      // The distance from the centre is the sine of the angle off axis.
      double px = u * 2.0 * std::sin(h / 2.0), py = v * 2.0 * std::sin(w / 2.0);
      double r2 = px * px + py * py;
      if (r2 > 1.0) return std::nullopt;
      return Vec3{px, py, std::sqrt(1.0 - r2)};
    }
    case View::Type::planisphere: {
      // Stereographic: the distance from the centre is tan(angle / 2).
      double px = u * 2.0 * std::sin(h / 2.0) / (1.0 + std::cos(h / 2.0));
      double py = v * 2.0 * std::sin(w / 2.0) / (1.0 + std::cos(w / 2.0));
      double r2 = px * px + py * py;
      double z = (1.0 - r2) / (1.0 + r2);
      return normalised({px * (1.0 + z), py * (1.0 + z), z});
    }
    case View::Type::cylindrical: {
      // Horizontal angle proportional to x; perspective vertically.
      double azimuth = u * h;
      double up = v * 2.0 * std::tan(w / 2.0);
      return normalised({std::sin(azimuth), up, std::cos(azimuth)});
    }
  }
  return std::nullopt;
}

std::string to_string(View::Type type) {
  switch (type) {
    case View::Type::perspective: return "perspective";
    case View::Type::parallel: return "parallel";
    case View::Type::angular_fisheye: return "angular fisheye";
    case View::Type::hemispherical_fisheye: return "hemispherical fisheye";
    case View::Type::planisphere: return "planisphere";
    case View::Type::cylindrical: return "cylindrical";
  }
  return "?";
}

}  // namespace wardtone
