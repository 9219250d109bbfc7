// SPDX-License-Identifier: MIT
#include "wardtone/core/view.hpp"

#include <cmath>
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

View parse_radiance_view(const std::string& options, const View& base) {
  View view = base;
  std::istringstream stream(options);
  std::vector<std::string> words;
  for (std::string word; stream >> word;) words.push_back(word);
  auto number_after = [&words](std::size_t& i, double& target) {
    if (i + 1 < words.size()) {
      try {
        target = std::stod(words[i + 1]);
        ++i;
      } catch (const std::exception&) {
        // A malformed number leaves the option as it was, as Radiance does.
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
      number_after(i, view.horizontal_degrees);
    } else if (word == "-vv") {
      number_after(i, view.vertical_degrees);
    } else if (word == "-vs") {
      number_after(i, view.shift);
    } else if (word == "-vl") {
      number_after(i, view.lift);
    }
  }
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
