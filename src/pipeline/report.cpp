// SPDX-License-Identifier: MIT
#include "pipeline/report.hpp"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "wardtone/core/acuity.hpp"
#include "wardtone/core/text.hpp"
#include "wardtone/version.hpp"

namespace wardtone {
namespace {

nlohmann::json primaries_json(const Primaries& p) {
  return {p.red.x, p.red.y, p.green.x, p.green.y, p.blue.x, p.blue.y, p.white.x, p.white.y};
}

}  // namespace

void add_visibility_matching(nlohmann::ordered_json& json, const Mapping& a) {
  // Only where asked for, so that every other report stays as it was.
  if (a.tone_operator && a.tone_operator->needs_foveal_samples()) {
    json["ceiling"] = to_string(a.settings.visibility.ceiling);
    json["Ldmin"] = a.ldmin;
    nlohmann::ordered_json curve = nlohmann::ordered_json::array();
    if (a.curve)
      for (std::size_t k = 0; k < a.curve->log_display.size(); ++k)
        curve.push_back({a.curve->world_luminance(k), std::exp(a.curve->log_display[k])});
    // World -> display luminance, cd/m²; empty where the linear mapping was used.
    json["tone_curve"] = curve;
  }
  if (a.settings.visibility.acuity)
    json["acuity_pixels_per_degree"] = pixels_per_degree(a.view, a.info.width, a.info.height);
  if (a.foveal) {
    json["foveal_samples"] = {a.foveal->columns, a.foveal->rows};
    if (!a.foveal->veil.empty()) {
      double largest = 0.0;
      for (double v : a.foveal->veil) largest = std::max(largest, v);
      nlohmann::ordered_json at_points = nlohmann::ordered_json::array();
      for (const FixationPoint& point : a.settings.gaze.fixations)
        at_points.push_back(a.foveal->veil_at(point.x, point.y));
      json["veil_max"] = largest;
      json["veil_fixation"] = at_points;
    }
  }
}

void add_picture_header(nlohmann::ordered_json& json, const ImageInfo& info) {
  json["width"] = info.width;
  json["height"] = info.height;
  json["format"] = info.format;
  json["units"] = info.absolute ? "absolute" : "relative";
  json["exposure"] = info.exposure;
  json["colorcorr"] = info.colorcorr;
  json["primaries"] = primaries_json(info.primaries);
  json["pixel_aspect"] = info.pixel_aspect;
  json["view"] = info.view;
}

void add_luminance_statistics(nlohmann::ordered_json& json, const LuminanceSummary& lum) {
  json["lum_min"] = lum.min;
  json["lum_max"] = lum.max;
  json["lum_mean"] = lum.mean;
  json["lum_logmean"] = lum.logmean;
  json["lum_median"] = lum.median ? nlohmann::ordered_json(*lum.median) : nullptr;
}

std::string report_json(const RunReport& report) {
  const Mapping& a = report.mapping;
  const ToneMapSettings& settings = a.settings;
  const ImageInfo& info = a.info;
  const LuminanceSummary& lum = a.luminance;
  const AdaptationSettings& adaptation = settings.adaptation;
  const DisplayEncoding& encoding = a.encoding;
  const double pixels = static_cast<double>(info.width) * static_cast<double>(info.height);

  nlohmann::ordered_json json;
  json["software"] = std::string("wardtone ") + version_string;
  json["input"] = report.input;
  json["output"] = report.output;
  json["output_format"] = report.output_format;
  add_picture_header(json, info);
  json["scale"] = a.scale;
  json["calibrate"] = settings.calibration
                          ? nlohmann::ordered_json{{"region",
                                                    {settings.calibration->region.x,
                                                     settings.calibration->region.y,
                                                     settings.calibration->region.width,
                                                     settings.calibration->region.height}},
                                                   {"luminance", settings.calibration->luminance}}
                          : nullptr;
  json["adapt"] = to_string(adaptation.kind);
  if (adaptation.region) {
    const Region& r = *adaptation.region;
    json["region"] = {r.x, r.y, r.width, r.height};
  } else {
    json["region"] = nullptr;
  }
  const Gaze& gaze = settings.gaze;
  nlohmann::ordered_json fixations = nlohmann::ordered_json::array();
  for (const FixationPoint& point : gaze.fixations) fixations.push_back({point.x, point.y});
  json["fixation"] = fixations;
  json["fovea_degrees"] = gaze.fovea_degrees;
  json["fovea_pixels"] = a.fovea_pixels;
  json["fixation_Lwa"] = a.fixation_lwa;
  json["view_type"] = to_string(a.view.type);
  json["view_degrees"] = {a.view.horizontal_degrees, a.view.vertical_degrees};
  json["exclude_above"] = adaptation.exclude_above ? nlohmann::ordered_json(*adaptation.exclude_above) : nullptr;
  json["Lwa"] = a.lwa;
  json["Ldmax"] = a.ldmax;
  json["Lda"] = a.lda;
  json["m"] = a.m;
  json["n"] = a.n;
  json["method"] = a.method();
  nlohmann::ordered_json factors = nlohmann::ordered_json::object();
  for (const auto& [name, value] : a.factors) factors[name] = value;
  json["method_factors"] = factors;
  add_visibility_matching(json, a);
  json["statistic_pixels"] = lum.pixels;
  add_luminance_statistics(json, lum);
  json["half_sum_pixel_fraction"] = lum.half_sum_pixel_fraction;
  // The display's peak is Ldmax and its transfer is encode.
  json["display"] = encoding.display;
  json["display_primaries"] = primaries_json(encoding.primaries);
  json["encode"] = encoding.transfer.name();
  json["bits"] = encoding.bits;
  json["clip"] = clip_mode_name(encoding.clip);
  json["clipped_pixels"] = report.render.clipped_pixels;
  json["clipped_fraction"] = pixels > 0 ? static_cast<double>(report.render.clipped_pixels) / pixels : 0.0;
  json["excluded_pixels"] = lum.excluded_pixels;
  json["invalid_pixels"] = lum.invalid_pixels;
  json["warnings"] = a.warnings;
  for (const auto& [key, value] : report.extra_fields) json[key] = value;
  json["seconds"] = report.seconds;
  return json_text(std::move(json));
}

namespace {

void make_strings_valid(nlohmann::ordered_json& json) {
  if (json.is_string()) {
    json = valid_utf8(json.get_ref<const std::string&>());
  } else if (json.is_structured()) {
    for (auto& element : json) make_strings_valid(element);
  }
}

}  // namespace

std::string json_text(nlohmann::ordered_json json) {
  make_strings_valid(json);
  // Keys are the program's own; values are valid now. Replace, never throw,
  // should either ever not be.
  return json.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n";
}

}  // namespace wardtone
