// SPDX-License-Identifier: MIT
#pragma once

#include <string>
#include <utility>
#include <vector>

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

// The report as indented JSON text, ending in a newline.
std::string report_json(const RunReport& report);

}  // namespace wardtone
