// SPDX-License-Identifier: MIT
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "wardtone/pipeline/tone_map.hpp"

namespace wardtone {

// Everything a run's report says; the keys are documented in the README.
struct RunReport {
  std::string input;
  std::string output;
  std::string output_format;
  Mapping mapping;  // its settings are the run's
  RenderResult render;
  double seconds = 0.0;
  // Figures of the extra outputs (visib_* keys), written before "seconds".
  std::vector<std::pair<std::string, double>> extra_fields;
};

// The keys that the report and `wardtone info` share, written once:
// width .. view (the picture's header) and lum_min .. lum_median.
void add_picture_header(nlohmann::ordered_json& json, const ImageInfo& info);
void add_luminance_statistics(nlohmann::ordered_json& json, const LuminanceSummary& luminance);
// The histogram operator's ceiling, Ldmin and curve (world -> display
// luminance), and the foveal samples and veil; nothing for other mappings.
void add_visibility_matching(nlohmann::ordered_json& json, const Mapping& mapping);

// The report as indented JSON text, ending in a newline.
std::string report_json(const RunReport& report);

// Any JSON as indented text ending in a newline, every string made valid
// UTF-8 first (valid_utf8): names from files may hold any bytes, and the
// JSON library refuses to write those.
std::string json_text(nlohmann::ordered_json json);

}  // namespace wardtone
