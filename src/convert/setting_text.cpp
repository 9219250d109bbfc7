// SPDX-License-Identifier: MIT
#include "wardtone/setting_text.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <map>

#include "wardtone/core/errors.hpp"
#include "wardtone/operators/tone_operator.hpp"
#include "wardtone/option_text.hpp"

namespace wardtone::option_text {

const std::vector<std::string_view>& setting_names() {
  static const std::vector<std::string_view> names{
      "display",        "icc",   "intent", "ldmax",         "lda",   "adapt",     "region",
      "fixation",       "fovea", "fov",    "exclude-above", "scale", "calibrate", "encode",
      "bits",           "clip",  "method", "ceiling",       "ldmin", "glare",     "fixation-weight",
      "mesopic-colour", "acuity", "human"};
  return names;
}

ToneMapSettings settings(const std::vector<std::pair<std::string, std::string>>& options) {
  std::map<std::string, std::string> given;
  for (const auto& [name, text] : options) {
    const auto& names = setting_names();
    if (std::find(names.begin(), names.end(), name) == names.end())
      throw UsageError("", fmt::format("unknown setting '{}'", name));
    given[name] = text;
  }
  const auto has = [&](const char* name) { return given.contains(name); };
  ToneMapSettings settings;
  // The display first: its preset sets Ldmax, Lda, bits and the transfer
  // that the options after it may overrule.
  if (has("intent") && !has("icc")) throw UsageError("--intent", "applies to --icc only");
  if (has("display")) {
    if (has("icc")) throw UsageError("", "--display and --icc both name the display; give one");
    display(given["display"], settings);
  }
  if (has("icc")) icc(given["icc"], has("intent") ? given["intent"] : "relative", settings);
  if (has("ldmax")) settings.ldmax = positive(given["ldmax"], "--ldmax");
  if (has("lda")) settings.lda = positive(given["lda"], "--lda");
  if (has("adapt")) adaptation(given["adapt"], settings.adaptation);
  if (has("region")) settings.adaptation.region = region(given["region"], "--region");
  if (has("fixation")) {
    if (has("region")) throw UsageError("", "--region and --fixation both choose the adaptation area; give one");
    settings.gaze.fixations = fixations(given["fixation"]);
  }
  if (has("fovea")) settings.gaze.fovea_degrees = positive(given["fovea"], "--fovea");
  if (has("fov")) settings.gaze.field_of_view = field_of_view(given["fov"]);
  if (has("exclude-above")) settings.adaptation.exclude_above = positive(given["exclude-above"], "--exclude-above");
  if (has("scale")) settings.scale = positive(given["scale"], "--scale");
  if (has("calibrate")) {
    if (settings.scale) throw UsageError("", "--scale and --calibrate both set the scale; give one of them");
    settings.calibration = calibration(given["calibrate"]);
  }
  if (has("encode")) settings.encoding.transfer = transfer(given["encode"]);
  if (has("bits")) {
    const std::string& bits = given["bits"];
    // The command line's own words (CLI11's check of --bits).
    if (bits != "8" && bits != "10" && bits != "12" && bits != "16")
      throw UsageError("--bits", fmt::format("{} not in {{8,10,12,16}}", bits));
    settings.encoding.bits = std::stoi(bits);
  }
  if (has("clip")) settings.encoding.clip = clip(given["clip"]);
  if (has("method")) {
    if (find_tone_operator(given["method"]) == nullptr)
      throw UsageError("", fmt::format("--method: expected {}, not '{}'", tone_operator_names(), given["method"]));
    settings.method = given["method"];
  }
  VisibilitySettings& visibility = settings.visibility;
  if (has("ceiling")) {
    const std::string& text = given["ceiling"];
    if (text == "human")
      visibility.ceiling = Ceiling::human;
    else if (text == "blackwell")
      visibility.ceiling = Ceiling::blackwell;
    else if (text == "linear")
      visibility.ceiling = Ceiling::linear;
    else
      throw UsageError("--ceiling", fmt::format("expected human, blackwell or linear, not '{}'", text));
  }
  if (has("ldmin")) visibility.ldmin = positive(given["ldmin"], "--ldmin");
  // A switch as text: Python's True and False, the command line's flag.
  auto on_off = [&](const char* name) {
    const std::string& text = given[name];
    if (text == "1" || text == "true" || text == "True" || text == "on") return true;
    if (text == "0" || text == "false" || text == "False" || text == "off") return false;
    throw UsageError(std::string("--") + name, fmt::format("expected on or off, not '{}'", text));
  };
  if (has("glare")) visibility.glare = on_off("glare");
  if (has("mesopic-colour")) visibility.mesopic_colour = on_off("mesopic-colour");
  if (has("acuity")) visibility.acuity = on_off("acuity");
  // pcond -h: the histogram with the human ceiling, glare, colour loss and
  // the loss of acuity.
  if (has("human") && on_off("human")) {
    if (has("method") && given["method"] != "histogram")
      throw UsageError("--human",
                       fmt::format("is the histogram method's human mode, not --method {}", given["method"]));
    if (has("ceiling") && given["ceiling"] != "human")
      throw UsageError("--human", fmt::format("uses the human ceiling, not --ceiling {}", given["ceiling"]));
    settings.method = "histogram";
    visibility.glare = true;
    visibility.mesopic_colour = true;
    visibility.acuity = true;
  }
  if (has("fixation-weight")) {
    if (!has("fixation")) throw UsageError("--fixation-weight", "weights the --fixation discs; give --fixation");
    const double weight = number(given["fixation-weight"], "--fixation-weight");
    if (!(weight >= 0.0 && weight <= 1.0))
      throw UsageError("--fixation-weight",
                       fmt::format("a share must lie in 0 .. 1, not {}", given["fixation-weight"]));
    visibility.fixation_weight = weight;
  }
  settings.clip_by_method = !has("clip");
  if ((has("ceiling") || has("ldmin")) && settings.method != "histogram")
    throw UsageError(has("ceiling") ? "--ceiling" : "--ldmin", "applies to --method histogram only");
  return settings;
}

}  // namespace wardtone::option_text
