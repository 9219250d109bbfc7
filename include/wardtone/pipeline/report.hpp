// SPDX-License-Identifier: MIT
#pragma once

#include <string>

#include "wardtone/pipeline/tone_map.hpp"

namespace wardtone {

// Everything a run's report says; the keys are documented in the README.
struct RunReport {
  std::string input;
  std::string output;
  std::string output_format;
  ToneMapSettings settings;
  Analysis analysis;
  RenderResult render;
  double seconds = 0.0;
};

// The report as indented JSON text, ending in a newline.
std::string report_json(const RunReport& report);

}  // namespace wardtone
