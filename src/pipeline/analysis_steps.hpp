// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// The two ends of analyse() that do not read pixels: checking the settings
/// against the picture (begin) and turning the statistics into the Mapping
/// (finish). analyse() runs its passes between them; BlockStatistics runs
/// them around statistics gathered block by block elsewhere, so both make
/// the same Mapping from the same statistics.

#include <functional>
#include <optional>
#include <span>

#include "wardtone/core/adaptation.hpp"
#include "wardtone/pipeline/adaptation_area.hpp"
#include "wardtone/pipeline/mapping.hpp"

namespace wardtone::analysis_steps {

struct Start {
  Mapping mapping;      ///< settings, operator, display levels, info (scaled), scale, warnings
  ResolvedArea area;    ///< the statistic's area
  Vec3 weights{};       ///< stored values to cd/m², the scale included
};

/// Checks the settings against `info` and resolves the scale (calling
/// `calibrate` with the unscaled info for a calibration) and the area.
/// Throws what analyse() throws for them.
Start begin(const ImageInfo& info, const ToneMapSettings& settings,
            const std::function<double(const ImageInfo&)>& calibrate);

/// The rods' statistic and adaptation, for operators that need them.
struct Scotopic {
  LuminanceSummary summary;
  double lwa = 0.0;
};

/// Completes the Mapping from the adaptation area's statistics: warnings,
/// the operator's factors, and the checks that refuse an unusable mapping.
void finish(Mapping& mapping, const LuminanceSummary& summary, const std::optional<Scotopic>& scotopic);

}  // namespace wardtone::analysis_steps
