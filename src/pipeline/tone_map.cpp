// SPDX-License-Identifier: MIT
#include "wardtone/pipeline/tone_map.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "core/luminance_row.hpp"
#include "memory/page_buffer.hpp"
#include "parallel/parallel_for.hpp"
#include "pipeline/acuity_filter.hpp"
#include "pipeline/analysis_steps.hpp"
#include "pipeline/foveal_accumulator.hpp"
#include "pipeline/pixel_adjustment.hpp"
#include "pipeline/zero_border.hpp"
#include "wardtone/core/errors.hpp"
#include "wardtone/core/ferwerda.hpp"
#include "wardtone/core/fovea.hpp"
#include "wardtone/operators/tone_operator.hpp"
#include "wardtone/pipeline/adaptation_area.hpp"

namespace wardtone {
namespace {

// Share of pixels below which the mean counts as dominated by light sources.
constexpr double light_source_pixel_share = 0.01;

// A positive, finite, normal number: a denormal scale loses its precision
// and, through division, turns into infinity.
bool usable_factor(double value) { return std::isnormal(value) && value > 0.0; }

// Whether [start, start + length) lies within [0, size). Compared against
// what is left of the picture, never by adding: the numbers come from the
// user and may be anything up to INT64_MAX.
bool span_inside(std::int64_t start, std::int64_t length, std::int64_t size) {
  return start >= 0 && length > 0 && start < size && length <= size - start;
}

void check_region(const Region& region, const ImageInfo& info, const char* option) {
  const bool inside =
      span_inside(region.x, region.width, info.width) && span_inside(region.y, region.height, info.height);
  if (!inside)
    throw InvalidSetting("", fmt::format("{} {},{},{},{} does not lie inside the {}x{} picture", option, region.x,
                                         region.y, region.width, region.height, info.width, info.height));
}

// Rows per band: a band is what one call to the reader decodes and what the
// threads then share, so it holds enough pixels to keep them busy and to
// amortise starting them, and little enough to stay bounded in memory.
constexpr std::int64_t band_pixels = std::int64_t{1} << 18;
// Rows of fewer pixels than this in a band stay on one thread.
constexpr std::int64_t min_parallel_pixels = std::int64_t{1} << 15;

std::int64_t band_rows(const ImageInfo& info) {
  return std::clamp<std::int64_t>(band_pixels / std::max<std::int64_t>(info.width, 1), 1, info.height);
}

std::int64_t min_parallel_rows(const ImageInfo& info) {
  return std::max<std::int64_t>(2, min_parallel_pixels / std::max<std::int64_t>(info.width, 1));
}

// One or two consecutive rows of a band, as for_each_row_pair hands them
// out: two, so that the statistic can sum both at once.
struct RowPair {
  std::int64_t y = 0;  // the first row's
  std::size_t count = 0;
  std::array<std::span<const float>, 2> stored;
  std::array<std::span<const double>, 2> luminance;
};

// Reads the picture band by band and calls visit(thread, rows) for every
// pair of rows (the band's last may be one; a band of few rows goes a row
// at a time), spread over the threads; then band_done(first_row, rows) on
// the calling thread. Restarts the reader.
template <typename PairVisitor, typename BandDone>
void for_each_row_pair(ImageReader& reader, const Vec3& weights, PairVisitor&& visit, BandDone&& band_done) {
  const ImageInfo& info = reader.info();
  const auto width = static_cast<std::size_t>(info.width);
  const std::int64_t rows_per_band = band_rows(info);
  memory::PageBuffer<float> band(static_cast<std::size_t>(rows_per_band) * width * 3);
  std::vector<std::vector<double>> luminance(2 * static_cast<std::size_t>(parallel::thread_count()),
                                             std::vector<double>(width));
  for (std::int64_t first = 0; first < info.height; first += rows_per_band) {
    const std::int64_t rows = std::min(rows_per_band, info.height - first);
    const std::span<float> floats(band.data(), static_cast<std::size_t>(rows) * width * 3);
    reader.read_rows(floats);
    // Pairs only where each thread still gets several: a band of rows
    // wider than 2^16 pixels holds two or three, one pair.
    const std::int64_t per_visit = rows >= 4 * parallel::usable_threads() ? 2 : 1;
    parallel::for_each_index(
        (rows + per_visit - 1) / per_visit,
        [&](std::int64_t visit_index, int thread) {
          const std::int64_t row = per_visit * visit_index;
          RowPair visited{first + row, static_cast<std::size_t>(std::min(per_visit, rows - row)), {}, {}};
          for (std::size_t k = 0; k < visited.count; ++k) {
            const auto r = static_cast<std::size_t>(row) + k;
            visited.stored[k] = std::span<const float>(floats).subspan(r * width * 3, width * 3);
            std::vector<double>& row_lum = luminance[2 * static_cast<std::size_t>(thread) + k];
            detail::row_luminance(visited.stored[k], weights, row_lum);
            visited.luminance[k] = row_lum;
          }
          visit(thread, visited);
        },
        (min_parallel_rows(info) + per_visit - 1) / per_visit);
    band_done(first, rows);
  }
  reader.restart();
}

// The rods' adaptation statistic for Ferwerda's method: the statistic
// --adapt chose, over the scotopic luminance of the pixels that the
// photopic statistic takes. A pixel it leaves out (invalid, or a light
// source at or above the threshold) is handed over as NaN, which the
// scotopic statistic, built without a threshold, leaves out in turn: a
// threshold in photopic cd/m² means nothing for scotopic values.
class RodAdaptation {
 public:
  RodAdaptation(const AdaptationSettings& photopic, const ImageInfo& info, const Mat3& to_xyz)
      : to_xyz_(to_xyz),
        exclude_above_(photopic.exclude_above.value_or(std::numeric_limits<double>::infinity())),
        statistics_(without_threshold(photopic), info.width, info.height),
        scotopic_(static_cast<std::size_t>(info.width)) {}

  void add_row(std::int64_t y, std::span<const float> row, std::span<const double> luminance, RowTotals& totals) {
    statistics_.add_row(y, scotopic_row(row, luminance), totals);
  }
  void add_totals(const RowTotals& totals) { statistics_.add_totals(totals); }
  void merge(const RodAdaptation& other) { statistics_.merge(other.statistics_); }
  void merge_second_pass(const RodAdaptation& other) { statistics_.merge_second_pass(other.statistics_); }
  bool needs_second_pass() const { return statistics_.needs_second_pass(); }
  void begin_second_pass() { statistics_.begin_second_pass(); }
  void add_row_second_pass(std::int64_t y, std::span<const float> row, std::span<const double> luminance) {
    statistics_.add_row_second_pass(y, scotopic_row(row, luminance));
  }

  // A fixed Lwa is photopic; the rods get it times the area's scotopic-to-
  // photopic ratio of means, the colour of the light they would adapt to.
  LuminanceSummary summary() const { return statistics_.summary(); }
  double lwa(const AdaptationSettings& settings, const LuminanceSummary& photopic) const {
    const LuminanceSummary scotopic = statistics_.summary();
    if (settings.kind == AdaptationKind::fixed) {
      const double ratio = scotopic.mean / photopic.mean;
      return settings.fixed_luminance * (photopic.mean > 0.0 && std::isfinite(ratio) ? ratio : 1.0);
    }
    return scotopic.pixels > 0 ? world_adaptation(settings, scotopic) : 0.0;
  }

 private:
  static AdaptationSettings without_threshold(AdaptationSettings settings) {
    settings.exclude_above.reset();
    return settings;
  }

  std::span<const double> scotopic_row(std::span<const float> row, std::span<const double> luminance) {
    const Mat3& m = to_xyz_;
    for (std::size_t x = 0; x < scotopic_.size(); ++x) {
      const double value = luminance[x];
      if (!(value >= 0.0) || value == std::numeric_limits<double>::infinity() || value >= exclude_above_) {
        scotopic_[x] = std::numeric_limits<double>::quiet_NaN();
        continue;
      }
      const double r = row[3 * x], g = row[3 * x + 1], b = row[3 * x + 2];
      scotopic_[x] = scotopic_luminance(m[0][0] * r + m[0][1] * g + m[0][2] * b, m[1][0] * r + m[1][1] * g + m[1][2] * b,
                                        m[2][0] * r + m[2][1] * g + m[2][2] * b);
    }
    return scotopic_;
  }

  Mat3 to_xyz_;
  double exclude_above_;
  LuminanceStatistics statistics_;
  std::vector<double> scotopic_;
};

// Every statistic of a pass, one copy per thread: the photopic ones (the
// adaptation area first, then one per fixation point) and, for Ferwerda's
// method, the rods'. The threads' copies merge at the end; the order-
// dependent sums go through RowTotals in row order (see LuminanceStatistics).
struct StatisticsSet {
  std::vector<LuminanceStatistics> areas;
  std::optional<RodAdaptation> rods;
  std::optional<detail::ZeroBorder> border;  // only where no view says the picture is a fisheye

  std::size_t totals_per_row() const { return areas.size() + (rods ? 1 : 0); }

  // `totals`: totals_per_row() for each row of the pair.
  void add_rows(const RowPair& rows, std::span<RowTotals> totals) {
    const std::size_t per_row = totals_per_row();
    for (std::size_t i = 0; i < areas.size(); ++i) {
      if (rows.count == 2) {
        areas[i].add_two_rows(rows.y, rows.luminance[0], rows.luminance[1], totals[i], totals[per_row + i]);
      } else {
        areas[i].add_row(rows.y, rows.luminance[0], totals[i]);
      }
    }
    for (std::size_t k = 0; k < rows.count; ++k) {
      const std::int64_t y = rows.y + static_cast<std::int64_t>(k);
      if (rods) rods->add_row(y, rows.stored[k], rows.luminance[k], totals[k * per_row + areas.size()]);
      if (border) border->add_row(y, rows.luminance[k]);
    }
  }
  void add_totals(std::span<const RowTotals> totals) {
    for (std::size_t i = 0; i < areas.size(); ++i) areas[i].add_totals(totals[i]);
    if (rods) rods->add_totals(totals[areas.size()]);
  }
  void begin_second_pass() {
    for (auto& statistic : areas)
      if (statistic.needs_second_pass()) statistic.begin_second_pass();
    if (rods) rods->begin_second_pass();
  }
  void add_row_second_pass(std::int64_t y, std::span<const float> row, std::span<const double> luminance) {
    for (auto& statistic : areas)
      if (statistic.needs_second_pass()) statistic.add_row_second_pass(y, luminance);
    if (rods) rods->add_row_second_pass(y, row, luminance);
  }
  void merge(const StatisticsSet& other, bool second_pass) {
    for (std::size_t i = 0; i < areas.size(); ++i) {
      if (!second_pass) {
        areas[i].merge(other.areas[i]);
      } else if (areas[i].needs_second_pass()) {
        areas[i].merge_second_pass(other.areas[i]);
      }
    }
    if (rods) second_pass ? rods->merge_second_pass(*other.rods) : rods->merge(*other.rods);
    if (border && !second_pass) border->merge(*other.border);
  }
};

// What a first pass gathers of the foveal image: the cells' sums (of the
// stored luminance), the luminances of their pixels as the statistics see
// them, or both.
struct FovealGathering {
  detail::FovealAccumulator* accumulator = nullptr;
  bool sums = false;
  bool pixel_luminances = false;
};

// One pass over the picture into `set`; the second pass (median) when asked.
// Each thread works on its own copy of `set` as it was before the pass,
// made the first time the thread gets a row, and the copies merge into it
// at the end.
//
// `foveal` gathers what it names of the foveal image in the same pass;
// `veil`, when active, is what the statistics see instead of the stored
// luminance (--glare).
void run_statistics_pass(ImageReader& reader, const Vec3& weights, StatisticsSet& set, bool second_pass,
                         FovealGathering foveal = {}, const detail::PixelAdjustment* veil = nullptr) {
  const std::size_t per_row = set.totals_per_row();
  const ImageInfo& info = reader.info();
  const bool veiled = veil != nullptr && veil->active();
  const auto width = static_cast<std::size_t>(info.width);
  std::vector<std::vector<float>> veiled_rows(veiled ? 2 * static_cast<std::size_t>(parallel::thread_count()) : 0,
                                              std::vector<float>(width * 3));
  std::vector<std::vector<double>> veiled_luminance(veiled_rows.size(), std::vector<double>(width));
  // `set` takes each band's totals while the pass runs; copies start from
  // the state before it.
  const StatisticsSet before = set;
  std::vector<std::optional<StatisticsSet>> workers(static_cast<std::size_t>(parallel::thread_count()));
  auto worker = [&](int thread) -> StatisticsSet& {
    std::optional<StatisticsSet>& copy = workers[static_cast<std::size_t>(thread)];
    if (!copy) copy.emplace(before);
    return *copy;
  };
  const std::int64_t rows_per_band = band_rows(info);
  std::vector<RowTotals> totals(static_cast<std::size_t>(rows_per_band) * per_row);
  detail::FovealAccumulator* const sums = foveal.sums ? foveal.accumulator : nullptr;
  detail::FovealAccumulator* const pixels = foveal.pixel_luminances ? foveal.accumulator : nullptr;
  // The rows' visitor, made twice: with the pixels' count in it, the
  // statistics pass of every other method measured 5 % slower
  // (bench analyse_memory), though it never counted.
  auto visitor = [&]<bool count_pixels>() {
    return [&](int thread, const RowPair& rows) {
      RowPair seen = rows;
      for (std::size_t k = 0; k < rows.count; ++k) {
        const std::int64_t y = rows.y + static_cast<std::int64_t>(k);
        if (sums) sums->add_row(y, rows.luminance[k]);
        if (veiled) {
          const std::size_t scratch = 2 * static_cast<std::size_t>(thread) + k;
          veil->apply(static_cast<double>(y), rows.stored[k], rows.luminance[k], veiled_rows[scratch],
                      veiled_luminance[scratch]);
          seen.stored[k] = veiled_rows[scratch];
          seen.luminance[k] = veiled_luminance[scratch];
        }
        if constexpr (count_pixels) pixels->add_pixel_luminances(y, seen.luminance[k]);
        if (second_pass) worker(thread).add_row_second_pass(y, seen.stored[k], seen.luminance[k]);
      }
      if (!second_pass) {
        const auto r = static_cast<std::size_t>(rows.y % rows_per_band);
        worker(thread).add_rows(seen, std::span(totals).subspan(r * per_row, rows.count * per_row));
      }
    };
  };
  auto band_done = [&](std::int64_t first, std::int64_t rows) {
    if (sums) sums->band_done(first, rows);
    if (pixels) pixels->pixel_luminances_done(first, rows);
    if (second_pass) return;
    for (std::int64_t r = 0; r < rows; ++r)
      set.add_totals(std::span<const RowTotals>(totals).subspan(static_cast<std::size_t>(r) * per_row, per_row));
  };
  if (pixels)
    for_each_row_pair(reader, weights, visitor.template operator()<true>(), band_done);
  else
    for_each_row_pair(reader, weights, visitor.template operator()<false>(), band_done);
  for (const std::optional<StatisticsSet>& copy : workers)
    if (copy) set.merge(*copy, second_pass);
}

// The extra pass of --calibrate: the region's mean luminance at scale 1.
double calibrated_scale(ImageReader& reader, const Calibration& calibration, const Vec3& weights) {
  AdaptationSettings settings;
  settings.region = calibration.region;
  StatisticsSet set;
  set.areas.emplace_back(settings, reader.info().width, reader.info().height);
  run_statistics_pass(reader, weights, set, false);
  LuminanceSummary summary = set.areas.front().summary();
  if (!(summary.mean > 0.0))
    throw InvalidSetting("", fmt::format("--calibrate: the region's mean luminance is {}, so no scale can make it {} "
                                         "cd/m²", summary.mean, calibration.luminance));
  const double scale = calibration.luminance / summary.mean;
  if (!usable_factor(scale))
    throw InvalidSetting("", fmt::format("--calibrate: the region's mean luminance is {}, so the scale that makes it "
                                         "{} cd/m² would be {}, beyond double range",
                                         summary.mean, calibration.luminance, scale));
  return scale;
}


// How the display would clip, for the count of an output that does not.
struct DisplayClip {
  ClipMode mode = ClipMode::channel;
  Vec3 weights{};  // the display's luminance weights, for desaturate

  static DisplayClip of(const DisplayEncoding& encoding) {
    DisplayClip clip{encoding.clip, {}};
    // The DisplayMapper made before it has refused primaries without weights.
    if (clip.mode == ClipMode::desaturate) clip.weights = luminance_weights(encoding.primaries).value();
    return clip;
  }
};

// HDR outputs keep the display values unclipped; clipping is still counted,
// as the display would clip them, so that the report means the same for
// every output.
template <bool with_scotopic>
std::int64_t linear_display_pixels(std::span<const float> in, const Mat3& matrix, const ScotopicTerm* rods,
                                   const DisplayClip& clip, std::span<float> out) {
  std::int64_t clipped = 0;
  for (std::size_t i = 0; i < in.size(); i += 3) {
    Vec3 pixel{in[i], in[i + 1], in[i + 2]};
    Vec3 display{display_channel(matrix[0], pixel[0], pixel[1], pixel[2]),
                 display_channel(matrix[1], pixel[0], pixel[1], pixel[2]),
                 display_channel(matrix[2], pixel[0], pixel[1], pixel[2])};
    if constexpr (with_scotopic) {
      const double scotopic = rods->display_value(pixel[0], pixel[1], pixel[2]);
      for (double& v : display) v += scotopic;
    }
    for (std::size_t c = 0; c < 3; ++c) out[i + c] = static_cast<float>(display[c]);
    clipped += clipped_high(display, clip.mode, clip.weights) ? 1 : 0;
  }
  return clipped;
}

// Branches once per row, as DisplayMapper does.
std::int64_t linear_display_row(std::span<const float> in, const Mat3& matrix, const std::optional<ScotopicTerm>& rods,
                                const DisplayClip& clip, std::span<float> out) {
  return rods ? linear_display_pixels<true>(in, matrix, &*rods, clip, out)
              : linear_display_pixels<false>(in, matrix, nullptr, clip, out);
}

// Ldmax and Lda within [min_display_luminance, max_display_luminance]: with
// Lwa at most max_statistic_luminance that keeps Ward's m and n = m / Ldmax
// normal, finite doubles. A denormal Ldmax passed as "positive" made n
// infinite.
void check_display_parameters(double ldmax, double lda) {
  auto check = [](double value, const char* option) {
    if (!(value >= min_display_luminance && value <= max_display_luminance))
      throw InvalidSetting(option, fmt::format("must lie in {:g} .. {:g} cd/m², not {}", min_display_luminance,
                                               max_display_luminance, value));
  };
  check(ldmax, "--ldmax");
  check(lda, "--lda");
}

// ToneMapSettings::scale: a double that is 1 unless given, or (once the
// settings say whether it was given) a std::optional<double>. The relative-
// units warning must not appear for an explicit --scale 1, which only the
// optional can tell.
template <typename Scale>
double scale_value(const Scale& scale) {
  if constexpr (requires { scale.has_value(); })
    return scale.value_or(1.0);
  else
    return scale;
}
template <typename Scale>
bool scale_given(const Scale& scale) {
  if constexpr (requires { scale.has_value(); })
    return scale.has_value();
  else
    return scale != 1.0;
}

// Every setting that analyse can check before reading a pixel.
void check_settings(const ToneMapSettings& settings, const ImageInfo& info) {
  const double scale = scale_value(settings.scale);
  if (!usable_factor(scale))
    throw InvalidSetting("--scale", fmt::format("must be a positive number of normal size, not {}", scale));
  const AdaptationSettings& adaptation = settings.adaptation;
  if (adaptation.kind == AdaptationKind::fixed &&
      !(adaptation.fixed_luminance >= 0.0 && adaptation.fixed_luminance <= max_statistic_luminance))
    throw InvalidSetting("--adapt", fmt::format("a luminance must lie in 0 .. {:g} cd/m², not {}",
                                                max_statistic_luminance, adaptation.fixed_luminance));
  if (adaptation.region) check_region(*adaptation.region, info, "--region");
  if (settings.calibration) {
    const double luminance = settings.calibration->luminance;
    if (!(usable_factor(luminance) && luminance <= max_statistic_luminance))
      throw InvalidSetting("--calibrate", fmt::format("the luminance must lie in (0, {:g}] cd/m² and not be a "
                                                      "denormal, not {}",
                                                      max_statistic_luminance, luminance));
    check_region(settings.calibration->region, info, "--calibrate");
  }
  const Gaze& gaze = settings.gaze;
  if (!(gaze.fovea_degrees > 0.0 && gaze.fovea_degrees <= max_fovea_degrees))
    throw InvalidSetting("--fovea", fmt::format("the fovea's diameter must lie in (0, {:g}] degrees, not {}",
                                                max_fovea_degrees, gaze.fovea_degrees));
  if (gaze.field_of_view) {
    // A perspective view: above 0 and below 180 degrees each way.
    auto angle = [](double degrees) { return degrees >= std::numeric_limits<double>::min() && degrees < 180.0; };
    const auto& [horizontal, vertical] = *gaze.field_of_view;
    if (!angle(horizontal) || (vertical && !angle(*vertical)))
      throw InvalidSetting("--fov", fmt::format("a perspective view spans more than 0 and less than 180 degrees, not "
                                                "{},{}", horizontal, vertical.value_or(horizontal)));
  }
  if (!gaze.fixations.empty()) {
    if (gaze.fixations.size() > max_fixation_points)
      throw InvalidSetting("--fixation", fmt::format("{} points; at most {} are taken", gaze.fixations.size(),
                                                     max_fixation_points));
    for (const FixationPoint& point : gaze.fixations)
      if (!fixation_inside(point, info.width, info.height))
        throw InvalidSetting(
            "", fmt::format("--fixation {},{}: fixation point outside the picture: pixel centres are whole numbers "
                            "from 0,0 at the top-left, so a point of the {}x{} picture lies in [-0.5, {}) x [-0.5, {})",
                            point.x, point.y, info.width, info.height, static_cast<double>(info.width) - 0.5,
                            static_cast<double>(info.height) - 0.5));
  }
}

// The option that set the scale, for messages about what it did: "" (the
// file's own factors) when neither was given.
std::string scale_option(const ToneMapSettings& settings) {
  if (settings.calibration) return "--calibrate";
  return scale_given(settings.scale) ? "--scale" : "";
}

// The option most likely behind an unusable Lwa, m or n.
std::string mapping_culprit(const ToneMapSettings& settings) {
  if (settings.adaptation.kind == AdaptationKind::fixed) return "--adapt";
  if (std::string option = scale_option(settings); !option.empty()) return option;
  return settings.lda ? "--lda" : "--ldmax";
}

bool finite_matrix(const Mat3& matrix) {
  for (const auto& row : matrix)
    for (double value : row)
      if (!std::isfinite(value)) return false;
  return true;
}

}  // namespace

namespace analysis_steps {

Start begin(const ImageInfo& picture, const ToneMapSettings& settings,
            const std::function<double(const ImageInfo&)>& calibrate) {
  Start start;
  Mapping& analysis = start.mapping;
  analysis.tone_operator = find_tone_operator(settings.method);
  if (analysis.tone_operator == nullptr)
    throw InvalidSetting("--method", fmt::format("expected {}, not '{}'", tone_operator_names(), settings.method));
  const ToneOperator& tone_operator = *analysis.tone_operator;
  analysis.settings = settings;
  analysis.encoding = settings.encoding;
  analysis.info = picture;
  ImageInfo& info = analysis.info;
  const double ldmax = settings.ldmax;
  const double lda = settings.lda.value_or(settings.ldmax / 2.0);
  check_display_parameters(ldmax, lda);
  analysis.ldmax = ldmax;
  analysis.lda = lda;
  // PQ and HLG are written for the display's own peak.
  analysis.encoding.transfer.peak = ldmax;
  check_settings(settings, info);
  analysis.warnings = info.warnings;

  analysis.scale = scale_value(settings.scale);
  if (settings.calibration) {
    analysis.scale = calibrate(info);
  } else if (!info.absolute && !scale_given(settings.scale) && !tone_operator.credit().empty()) {
    analysis.warnings.push_back(
        fmt::format("{} values are relative, but {} method needs absolute luminances: give --scale K "
                    "(file value x K = cd/m²) or --calibrate x,y,w,h=L (a luminance-meter reading)",
                    info.format, tone_operator.credit()));
  }
  for (double& factor : info.to_absolute) {
    const double file_factor = factor;
    factor *= analysis.scale;
    // A scale can push a file's factor out of double range.
    if (!usable_factor(factor))
      throw InvalidSetting(scale_option(settings),
                           fmt::format("the file's factor {} times the scale {:g} gives {}: out of double range",
                                       file_factor, analysis.scale, factor));
  }

  start.area = resolve_adaptation_area(settings.adaptation, info, settings.gaze);
  analysis.view = start.area.view;
  if (start.area.fovea) analysis.fovea_pixels = start.area.fovea->pixel_count();
  start.weights = absolute_luminance_weights(info);
  return start;
}

void finish(Mapping& analysis, const LuminanceSummary& summary, const std::optional<Scotopic>& scotopic) {
  const ToneMapSettings& settings = analysis.settings;
  const double ldmax = analysis.ldmax;
  const double lda = analysis.lda;
  analysis.luminance = summary;
  const std::int64_t non_finite_or_negative = summary.invalid_pixels - summary.too_large_pixels;
  if (non_finite_or_negative > 0)
    analysis.warnings.push_back(fmt::format(
        "{} pixels have a non-finite or negative luminance; they are left out of every statistic",
        non_finite_or_negative));
  // Luminances beyond what a sum can hold come from a scale (or the file's
  // EXPOSURE) that is far off: say which, and refuse when nothing is left.
  const std::string scaled_by = scale_option(settings);
  const std::string scale_text = scaled_by.empty() ? std::string("the file's own factors")
                                                   : fmt::format("{} (scale {:g})", scaled_by, analysis.scale);
  if (summary.too_large_pixels > 0 && summary.pixels == 0 && settings.adaptation.kind != AdaptationKind::fixed)
    throw InvalidSetting(scaled_by, fmt::format("every luminance to adapt to is above {:g} cd/m², the most the "
                                                "statistics take; {} puts the picture out of range",
                                                max_statistic_luminance, scale_text));
  if (summary.too_large_pixels > 0)
    analysis.warnings.push_back(fmt::format(
        "{} pixels have a luminance above {:g} cd/m² after {}; they are left out of every statistic",
        summary.too_large_pixels, max_statistic_luminance, scale_text));

  if (summary.pixels == 0 && settings.adaptation.kind != AdaptationKind::fixed) {
    if (summary.excluded_pixels > 0)
      throw InvalidSetting("",
                           fmt::format("every one of the {} pixels in the adaptation area is at or above {} cd/m²; "
                                       "raise the threshold or leave it out",
                                       summary.excluded_pixels, *settings.adaptation.exclude_above));
    throw CorruptInput("", "no pixel has a finite, non-negative luminance to adapt to");
  }

  OperatorInput input{world_adaptation(settings.adaptation, summary), ldmax, lda, settings.adaptation.kind,
                      &analysis.luminance, std::nullopt};
  input.foveal = analysis.foveal.get();
  input.ldmin = settings.visibility.ldmin.value_or(ldmax / 100.0);
  input.ceiling = settings.visibility.ceiling;
  if (!(input.ldmin < ldmax))
    throw InvalidSetting("--ldmin", fmt::format("must lie below Ldmax ({:g} cd/m²), not {:g}", ldmax, input.ldmin));
  if ((settings.visibility.glare || settings.visibility.fixation_weight || settings.visibility.acuity) &&
      !analysis.foveal)
    throw InvalidSetting(settings.visibility.glare            ? "--glare"
                         : settings.visibility.fixation_weight ? "--fixation-weight"
                                                               : "--acuity",
                         "needs the whole picture's foveal samples, which this path does not gather (statistics merged "
                         "from blocks)");
  if (scotopic) {
    analysis.scotopic_luminance = scotopic->summary;
    input.lwa_scotopic = scotopic->lwa;
  }
  apply_operator(analysis, input);

  // The bounds above keep every factor finite; should an operator still
  // leave double range, refuse rather than write a meaningless picture.
  const bool black = summary.pixels > 0 && summary.max == 0.0;
  if (!std::isfinite(analysis.lwa) || !std::isfinite(analysis.m) || !std::isfinite(analysis.n) ||
      !(analysis.n >= 0.0) || (analysis.n == 0.0 && !black) || (!black && !finite_matrix(analysis.to_display)))
    throw InvalidSetting(mapping_culprit(settings),
                         fmt::format("gives no usable mapping: Lwa = {} cd/m², m = {}, n = {} (Ldmax {}, Lda {}, "
                                     "scale {:g})",
                                     analysis.lwa, analysis.m, analysis.n, ldmax, lda, analysis.scale));

  if (black)
    analysis.warnings.push_back("the picture is black (every luminance is 0); the output is black");
  if (settings.adaptation.kind == AdaptationKind::mean && summary.sum_positive() &&
      summary.half_sum_pixel_fraction < light_source_pixel_share)
    analysis.warnings.push_back(fmt::format(
        "{:.2g}% of the pixels carry half of the mean luminance ({:.4g} cd/m²), so a few light sources set Lwa; "
        "consider --adapt logmean or --exclude-above L",
        100.0 * summary.half_sum_pixel_fraction, summary.mean));
}

}  // namespace analysis_steps

Mapping analyse(ImageReader& reader, const ToneMapSettings& settings) {
  analysis_steps::Start start = analysis_steps::begin(reader.info(), settings, [&](const ImageInfo& unscaled) {
    return calibrated_scale(reader, *settings.calibration, absolute_luminance_weights(unscaled));
  });
  Mapping& analysis = start.mapping;
  const ImageInfo& info = analysis.info;
  const ResolvedArea& area = start.area;
  const Vec3& weights = start.weights;
  // The chosen area first, then one statistic per fixation point, all in the
  // same passes: the HTML report shows what each point alone would give.
  StatisticsSet statistics;
  statistics.areas.emplace_back(area.adaptation, info.width, info.height);
  if (settings.gaze.fixations.size() > 1) {
    for (const FixationPoint& point : settings.gaze.fixations) {
      Gaze single = settings.gaze;
      single.fixations = {point};
      statistics.areas.emplace_back(resolve_adaptation_area(settings.adaptation, info, single).adaptation,
                                    info.width, info.height);
    }
  }
  if (analysis.tone_operator->needs_scotopic()) statistics.rods.emplace(area.adaptation, info, absolute_xyz_matrix(info));
  if (info.view.empty() && !settings.gaze.field_of_view)
    statistics.border.emplace(info.width, info.height, info.data_window.value_or(Region{0, 0, info.width, info.height}));
  // The foveal image: in the statistics pass itself, except under --glare,
  // whose veil the statistics must already see (a reduced pass of its own).
  const VisibilitySettings& visibility = settings.visibility;
  const bool needs_foveal =
      analysis.tone_operator->needs_foveal_samples() || visibility.glare || visibility.fixation_weight ||
      visibility.acuity;
  // An operator that takes a curve from the samples also bounds it where
  // their pixels lie (METHOD.md §10.2).
  const bool pixel_luminances = analysis.tone_operator->needs_foveal_samples();
  std::optional<detail::FovealAccumulator> accumulator;
  std::shared_ptr<FovealImage> foveal;
  if (needs_foveal) {
    const char* option = analysis.tone_operator->needs_foveal_samples() ? "--method"
                         : visibility.glare                             ? "--glare"
                         : visibility.fixation_weight                   ? "--fixation-weight"
                                                                        : "--acuity";
    accumulator.emplace(info, analysis.view, band_rows(info), option, pixel_luminances);
  }
  auto finish_foveal = [&] {
    foveal = std::make_shared<FovealImage>(accumulator->finish());
    if (visibility.fixation_weight)
      weight_fixations(*foveal, analysis.view, settings.gaze.fixations, settings.gaze.fovea_degrees,
                       *visibility.fixation_weight);
    if (visibility.glare) add_glare(*foveal);
    analysis.foveal = foveal;
  };
  std::optional<detail::PixelAdjustment> veil;
  if (visibility.glare) {
    StatisticsSet none;
    run_statistics_pass(reader, weights, none, false, {&*accumulator, true, false});
    finish_foveal();
    veil.emplace(analysis, false);
  }
  const FovealGathering gathering{accumulator ? &*accumulator : nullptr, accumulator && !visibility.glare,
                                  pixel_luminances};
  run_statistics_pass(reader, weights, statistics, false, gathering, veil ? &*veil : nullptr);
  if (accumulator && !visibility.glare) finish_foveal();
  if (pixel_luminances) foveal->pixels = accumulator->pixels();
  if (statistics.areas.front().needs_second_pass()) {
    statistics.begin_second_pass();
    run_statistics_pass(reader, weights, statistics, true, {}, veil ? &*veil : nullptr);
  }
  for (std::size_t i = 1; i < statistics.areas.size(); ++i) {
    LuminanceSummary point = statistics.areas[i].summary();
    analysis.fixation_lwa.push_back(point.pixels > 0 ? world_adaptation(settings.adaptation, point) : 0.0);
  }

  if (statistics.border)
    if (std::optional<std::string> warning = statistics.border->warning()) analysis.warnings.push_back(*warning);
  const LuminanceSummary summary = statistics.areas.front().summary();
  std::optional<analysis_steps::Scotopic> scotopic;
  if (statistics.rods)
    scotopic = analysis_steps::Scotopic{statistics.rods->summary(), statistics.rods->lwa(settings.adaptation, summary)};
  analysis_steps::finish(analysis, summary, scotopic);
  return std::move(start.mapping);
}

RenderResult render(ImageReader& reader, const Mapping& mapping, ImageWriter& writer,
                    std::span<RowObserver* const> observers) {
  const ImageInfo& info = mapping.info;
  const Mat3& matrix = mapping.to_display;
  const std::optional<ScotopicTerm>& rods = mapping.scotopic;
  const DisplayMapper mapper(matrix, mapping.encoding, rods);
  const DisplayClip clip = DisplayClip::of(mapping.encoding);
  const Vec3 weights = absolute_luminance_weights(info);
  // A tone curve or a veil: each row is adjusted into scratch space first,
  // then mapped as any other.
  const detail::PixelAdjustment adjustment(mapping, true);
  const bool adjusted = adjustment.active();
  // --acuity: the rows arrive blurred where the fovea adapts to dim light,
  // and everything after (the curve, the extras) sees them so.
  std::optional<detail::AcuityFilter> acuity;
  if (mapping.settings.visibility.acuity) acuity.emplace(reader, mapping);
  ImageReader& source = acuity ? static_cast<ImageReader&>(*acuity) : reader;
  const auto threads = static_cast<std::size_t>(adjusted ? parallel::thread_count() : 0);
  std::vector<std::vector<float>> adjusted_rows(threads, std::vector<float>(static_cast<std::size_t>(info.width) * 3));
  std::vector<std::vector<double>> adjusted_luminance(threads,
                                                      std::vector<double>(static_cast<std::size_t>(info.width)));
  std::vector<std::vector<double>> world_luminance(threads, std::vector<double>(static_cast<std::size_t>(info.width)));
  const auto width = static_cast<std::size_t>(info.width);
  const std::size_t samples = width * 3;
  const std::int64_t rows_per_band = band_rows(info);
  const auto band_samples = static_cast<std::size_t>(rows_per_band) * samples;
  const SampleType sample_type = writer.sample_type();
  // Observers that read the stored values alone do not need the display's rows.
  const bool observed =
      std::any_of(observers.begin(), observers.end(), [](const RowObserver* o) { return o->needs_display_rows(); });
  // And of those, observers that read the display's values as well as the luminance.
  const bool displayed = std::any_of(observers.begin(), observers.end(), [](const RowObserver* o) {
    return o->needs_display_rows() && o->needs_display_codes();
  });

  // Observers get every view of each row whatever the writer takes.
  memory::PageBuffer<float> band(band_samples);
  memory::PageBuffer<std::uint8_t> codes8(sample_type == SampleType::uint8 ? band_samples : 0);
  memory::PageBuffer<std::uint16_t> codes16(displayed || sample_type == SampleType::uint16 ? band_samples : 0);
  memory::PageBuffer<float> linear(displayed || sample_type == SampleType::float32 ? band_samples : 0);
  std::vector<double> luminance(observed ? static_cast<std::size_t>(rows_per_band) * width : 0);
  std::vector<std::int64_t> clipped(static_cast<std::size_t>(rows_per_band));

  RenderResult result;
  for (std::int64_t first = 0; first < info.height; first += rows_per_band) {
    const std::int64_t rows = std::min(rows_per_band, info.height - first);
    const std::size_t used = static_cast<std::size_t>(rows) * samples;
    source.read_rows(std::span(band.data(), used));
    parallel::for_each_index(
        rows,
        [&](std::int64_t r, int thread) {
          const std::size_t at = static_cast<std::size_t>(r) * samples;
          auto row = std::span<const float>(band).subspan(at, samples);
          std::int64_t& row_clipped = clipped[static_cast<std::size_t>(r)];
          if (observed)
            detail::row_luminance(row, weights, std::span(luminance).subspan(static_cast<std::size_t>(r) * width, width));
          if (adjusted) {
            const auto t = static_cast<std::size_t>(thread);
            const std::span<const double> world =
                observed ? std::span<const double>(luminance).subspan(static_cast<std::size_t>(r) * width, width)
                         : std::span<const double>(world_luminance[t]);
            if (!observed) detail::row_luminance(row, weights, world_luminance[t]);
            adjustment.apply(static_cast<double>(first + r), row, world, adjusted_rows[t], adjusted_luminance[t]);
            row = adjusted_rows[t];
          }
          if (displayed) {
            linear_display_row(row, matrix, rods, clip, std::span(linear).subspan(at, samples));
            row_clipped = mapper.map_row(row, std::span(codes16).subspan(at, samples));
            if (sample_type == SampleType::uint8)
              for (std::size_t i = at; i < at + samples; ++i) codes8[i] = static_cast<std::uint8_t>(codes16[i]);
            return;
          }
          switch (sample_type) {
            case SampleType::uint8:
              row_clipped = mapper.map_row(row, std::span(codes8).subspan(at, samples));
              break;
            case SampleType::uint16:
              row_clipped = mapper.map_row(row, std::span(codes16).subspan(at, samples));
              break;
            case SampleType::float32:
              row_clipped = linear_display_row(row, matrix, rods, clip, std::span(linear).subspan(at, samples));
              break;
          }
        },
        min_parallel_rows(info));
    for (std::int64_t r = 0; r < rows; ++r) result.clipped_pixels += clipped[static_cast<std::size_t>(r)];
    switch (sample_type) {
      case SampleType::uint8: writer.write_rows(std::as_bytes(std::span(codes8.data(), used)), static_cast<std::size_t>(rows)); break;
      case SampleType::uint16: writer.write_rows(std::as_bytes(std::span(codes16.data(), used)), static_cast<std::size_t>(rows)); break;
      case SampleType::float32: writer.write_rows(std::as_bytes(std::span(linear.data(), used)), static_cast<std::size_t>(rows)); break;
    }
    if (!observed) {
      for (std::int64_t r = 0; r < rows; ++r) {
        const auto stored = std::span<const float>(band).subspan(static_cast<std::size_t>(r) * samples, samples);
        for (RowObserver* observer : observers) observer->observe(RenderedRow{first + r, stored, {}, {}, {}});
      }
      continue;
    }
    for (std::int64_t r = 0; r < rows; ++r) {
      const std::size_t at = static_cast<std::size_t>(r) * samples;
      const RenderedRow rendered{
          first + r, std::span<const float>(band).subspan(at, samples),
          std::span<const double>(luminance).subspan(static_cast<std::size_t>(r) * width, width),
          displayed ? std::span<const float>(linear).subspan(at, samples) : std::span<const float>(),
          displayed ? std::span<const std::uint16_t>(codes16).subspan(at, samples) : std::span<const std::uint16_t>()};
      for (RowObserver* observer : observers) observer->observe(rendered);
    }
  }
  writer.finish();
  for (RowObserver* observer : observers) observer->finish();
  return result;
}

}  // namespace wardtone
