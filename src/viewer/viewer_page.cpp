// SPDX-License-Identifier: MIT
#include "viewer/viewer_page.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string_view>

#include "pipeline/false_color.hpp"
#include "pipeline/html_report.hpp"
#include "pipeline/visibility.hpp"
#include "viewer/picture_encoding.hpp"
#include "viewer/viewer_assets.hpp"
#include "wardtone/core/histogram.hpp"
#include "wardtone/core/text.hpp"
#include "wardtone/operators/tone_operator.hpp"

namespace wardtone::detail {
namespace {

using nlohmann::ordered_json;

// The page's modules, by the names the main script imports them under.
constexpr std::string_view module_names[] = {"viewer_math.js", "viewer_picture.js", "viewer_command.js",
                                             "viewer_views.js"};

std::string_view asset(std::string_view name) {
  const std::string_view text = viewer_asset(name);
  if (text.empty()) throw std::logic_error(fmt::format("the viewer's {} was not compiled in", name));
  return text;
}

// Radiance's -vt letters, which the page's view_ray switches on.
std::string_view view_letter(View::Type type) {
  switch (type) {
    case View::Type::perspective:
      return "v";
    case View::Type::parallel:
      return "l";
    case View::Type::angular_fisheye:
      return "a";
    case View::Type::hemispherical_fisheye:
      return "h";
    case View::Type::planisphere:
      return "s";
    case View::Type::cylindrical:
      return "c";
  }
  return "v";
}

ordered_json matrix_json(const Mat3& matrix) {
  ordered_json rows = ordered_json::array();
  for (const Vec3& row : matrix) rows.push_back({row[0], row[1], row[2]});
  return rows;
}

ordered_json region_json(const std::optional<Region>& region) {
  if (!region) return nullptr;
  return {{"x", region->x}, {"y", region->y}, {"width", region->width}, {"height", region->height}};
}

// The options that the page cannot change but that the picture's values
// depend on, for its "copy command": the page's stored values already hold
// the scale, so a calibration is repeated as the scale it found (the same
// double, printed to round-trip).
ordered_json kept_arguments(const ConvertRequest& request, const Mapping& mapping) {
  const ToneMapSettings& settings = mapping.settings;
  ordered_json arguments = ordered_json::array();
  if (settings.scale || settings.calibration)
    arguments.insert(arguments.end(), {"--scale", fmt::format("{:.17g}", mapping.scale)});
  if (settings.gaze.field_of_view) {
    const auto& [horizontal, vertical] = *settings.gaze.field_of_view;
    arguments.insert(arguments.end(), {"--fov", vertical ? fmt::format("{:.17g},{:.17g}", horizontal, *vertical)
                                                         : fmt::format("{:.17g}", horizontal)});
  }
  if (settings.adaptation.exclude_above)
    arguments.insert(arguments.end(), {"--exclude-above", fmt::format("{:.17g}", *settings.adaptation.exclude_above)});
  if (!request.reader.exr_part.empty())
    arguments.insert(arguments.end(), {"--part", valid_utf8(request.reader.exr_part)});
  return arguments;
}

// False colour as --falsecolor paints it: the range it would take, its
// legend and the palette, each entry read back through false_color() (at
// the luminance that lands on it) so that the table stays where it is.
ordered_json false_colour_json(const ConvertRequest& request, const Mapping& mapping) {
  const FalseColorMap map = false_color_map(request.falsecolor, mapping.luminance);
  const bool linear = map.scale == FalseColorScale::linear;
  const double from = linear ? map.min : std::log10(map.min);
  const double span = (linear ? map.max : std::log10(map.max)) - from;
  ordered_json palette = ordered_json::array();
  for (int entry = 0; entry < 256; ++entry) {
    const double at = from + span * entry / 255.0;
    const auto colour = map.colour(linear ? at : std::pow(10.0, at));
    palette.push_back(ordered_json::array({colour[0], colour[1], colour[2]}));
  }
  ordered_json legend = ordered_json::array();
  for (double value : map.values) legend.push_back(ordered_json{{"value", value}, {"label", legend_label(value)}});
  return ordered_json{{"min", map.min},
                      {"max", map.max},
                      {"scale", linear ? "linear" : "log"},
                      {"palette", palette},
                      {"no_data", ordered_json::array({no_data_colour[0], no_data_colour[1], no_data_colour[2]})},
                      {"legend", legend}};
}

// The visibility map's classes in legend order, as --visibility paints them.
ordered_json visibility_json() {
  ordered_json classes = ordered_json::array();
  for (const VisibilityLegendEntry& entry : visibility_legend) {
    ordered_json colour =
        entry.painted ? ordered_json{entry.colour.red, entry.colour.green, entry.colour.blue} : ordered_json(nullptr);
    classes.push_back({{"key", entry.key}, {"label", entry.label}, {"colour", colour}});
  }
  const Vec3 weights = luminance_weights(srgb_primaries).value();
  return {{"classes", classes},
          {"dimming", visibility_map_dimming},
          {"display_weights", {weights[0], weights[1], weights[2]}}};
}

ordered_json page_data(const ConvertRequest& request, const Mapping& mapping, const ViewerPicture& picture,
                       PictureEncoding encoding) {
  const ToneMapSettings& settings = mapping.settings;
  const ImageInfo& info = mapping.info;
  ordered_json fixations = ordered_json::array();
  for (const FixationPoint& point : settings.gaze.fixations) fixations.push_back({point.x, point.y});
  ordered_json methods = ordered_json::array();
  // Every operator: the page maps each (viewer_math.js), and the browser
  // tests compare each with the library's, so a new one fails them until
  // the page knows it.
  for (const ToneOperator* tone_operator : tone_operators())
    methods.push_back({{"name", tone_operator->name()}, {"title", tone_operator->title()}});
  ordered_json warnings = ordered_json::array();
  for (const std::string& warning : mapping.warnings) warnings.push_back(valid_utf8(warning));
  const View& view = mapping.view;
  return {
      {"input", valid_utf8(request.input)},
      {"title", valid_utf8(std::filesystem::path(request.input).filename().string())},
      {"width", info.width},
      {"height", info.height},
      {"page_width", picture.width()},
      {"page_height", picture.height()},
      {"factor", picture.factor()},
      {"encoding", encoding == PictureEncoding::rgbe ? "rgbe" : "float32"},
      {"units", info.absolute ? "absolute" : "relative"},
      {"luminance_weights",
       {absolute_luminance_weights(info)[0], absolute_luminance_weights(info)[1], absolute_luminance_weights(info)[2]}},
      {"to_display", matrix_json(display_matrix(info, 1.0))},
      {"to_xyz", matrix_json(absolute_xyz_matrix(info))},
      {"view",
       {{"type", view_letter(view.type)},
        {"horizontal_degrees", view.horizontal_degrees},
        {"vertical_degrees", view.vertical_degrees},
        {"shift", view.shift},
        {"lift", view.lift}}},
      {"data_window", region_json(info.data_window)},
      {"methods", methods},
      {"settings",
       {{"method", mapping.method()},
        {"ldmax", mapping.ldmax},
        {"lda", settings.lda ? ordered_json(*settings.lda) : ordered_json(nullptr)},
        {"adapt", to_string(settings.adaptation.kind)},
        {"fixed_luminance", settings.adaptation.fixed_luminance},
        {"region", region_json(settings.adaptation.region)},
        {"fixations", fixations},
        {"fovea_degrees", settings.gaze.fovea_degrees},
        {"exclude_above",
         settings.adaptation.exclude_above ? ordered_json(*settings.adaptation.exclude_above) : ordered_json(nullptr)},
        {"encode", mapping.encoding.transfer.name()},
        // "method": no --clip, the operator's mapping chooses (OperatorFactors::clip).
        {"clip", settings.clip_by_method ? "method" : clip_mode_name(mapping.encoding.clip)},
        {"ldmin", settings.visibility.ldmin ? ordered_json(*settings.visibility.ldmin) : ordered_json(nullptr)},
        {"ceiling", to_string(settings.visibility.ceiling)}}},
      {"kept_arguments", kept_arguments(request, mapping)},
      {"warnings", warnings},
      {"false_colour", false_colour_json(request, mapping)},
      {"visibility", visibility_json()},
      // The library's own result for those settings, which the page shows until it re-maps.
      {"library", {{"Lwa", mapping.lwa}, {"m", mapping.m}, {"n", mapping.n}}},
  };
}

// JSON inside a <script> element: "<" only occurs inside strings, where
// \u003c means the same, so no "</script" can end the element early.
std::string script_json(const ordered_json& json) {
  const std::string text = json.dump(-1, ' ', false, ordered_json::error_handler_t::replace);
  std::string safe;
  safe.reserve(text.size());
  for (char c : text) safe += c == '<' ? std::string("\\u003c") : std::string(1, c);
  return safe;
}

void replace_marker(std::string& page, std::string_view marker, std::string_view text) {
  const std::size_t at = page.find(marker);
  if (at == std::string::npos) throw std::logic_error(fmt::format("viewer.html has no {}", marker));
  page.replace(at, marker.size(), text);
}

}  // namespace

std::string viewer_page(const ConvertRequest& request, const Mapping& mapping, const ViewerPicture& picture) {
  const PictureEncoding encoding = picture.factor() > 1 ? PictureEncoding::rgbe : PictureEncoding::float32;
  const std::string compressed = encode_viewer_picture(picture.pixels(), encoding);
  std::string page(asset("viewer.html"));
  // The modules keep their file names through an import map, so that the
  // main script's imports are the same in the page and in a checkout.
  ordered_json imports = ordered_json::object();
  for (std::string_view name : module_names) {
    const std::string_view text = asset(name);
    imports[std::string("./") + std::string(name)] = "data:text/javascript;base64," + base64_encode(text);
  }
  const std::string_view script = asset("viewer.js");
  if (script.find("</") != std::string_view::npos) throw std::logic_error("viewer.js holds \"</\"");
  const std::string title = html_escape(std::filesystem::path(request.input).filename().string());
  for (int heading = 0; heading < 2; ++heading)
    replace_marker(page, "<!--wardtone:title-->", title);  // <title> and <h1>
  replace_marker(page, "/*wardtone:style*/", asset("viewer.css"));
  replace_marker(page, "<!--wardtone:importmap-->", script_json({{"imports", imports}}));
  replace_marker(page, "<!--wardtone:data-->", script_json(page_data(request, mapping, picture, encoding)));
  replace_marker(page, "<!--wardtone:picture-->", base64_encode(compressed));
  replace_marker(page, "/*wardtone:script*/", script);
  return page;
}

}  // namespace wardtone::detail
