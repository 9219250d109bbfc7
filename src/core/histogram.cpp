// SPDX-License-Identifier: MIT
#include "wardtone/core/histogram.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "parallel/parallel_for.hpp"
#include "wardtone/core/ferwerda.hpp"
#include "wardtone/core/ward.hpp"

namespace wardtone {
namespace {

// Enough for any histogram: each pass either trims at least the tolerance
// or ends the loop, so 1 / 0.025 = 40 passes would already empty it.
constexpr int max_ceiling_passes = 1000;

double threshold(Ceiling ceiling, double la) {
  return ceiling == Ceiling::blackwell ? blackwell_threshold(la) : human_threshold(la);
}

// pixels[k][j]: how many pixels of bin k's luminance lie in samples of bin
// j, each sample's counted with its weight. A pixel's bin of a 32nd of an
// octave is shared among the histogram bins it overlaps, in proportion; the
// parts below the darkest sample lie on the curve's proportional foot, those
// above the brightest on its flat top, and take no bin's slope.
std::vector<double> pixels_by_bins(std::span<const double> brightness, std::span<const double> weights,
                                   const SamplePixels& pixels, double bmin, double step) {
  std::vector<double> by_bins(static_cast<std::size_t>(histogram_bins) * histogram_bins, 0.0);
  std::vector<double> log_edges(SamplePixels::bins + 1);
  for (int b = 0; b <= SamplePixels::bins; ++b)
    log_edges[static_cast<std::size_t>(b)] = std::log(SamplePixels::lower_edge(b));
  const double top = bmin + step * histogram_bins;
  for (std::size_t i = 0; i < brightness.size(); ++i) {
    if (brightness[i] != brightness[i]) continue;
    const double weight = weights.empty() ? 1.0 : weights[i];
    if (!(weight > 0.0)) continue;
    const auto own = std::min<std::size_t>(histogram_bins - 1, static_cast<std::size_t>((brightness[i] - bmin) / step));
    for (std::size_t c = pixels.first[i]; c < pixels.first[i + 1]; ++c) {
      const SamplePixels::Count& count = pixels.counts[c];
      const double low = log_edges[count.bin], high = log_edges[count.bin + 1u];
      const double from = std::max(low, bmin), to = std::min(high, top);
      if (!(to > from)) continue;
      const double per_log = weight * count.pixels / (high - low);
      const auto first = static_cast<std::size_t>((from - bmin) / step);
      for (std::size_t k = first; k < static_cast<std::size_t>(histogram_bins); ++k) {
        const double edge = bmin + step * static_cast<double>(k);
        const double part = std::min(to, edge + step) - std::max(from, edge);
        if (part > 0.0) by_bins[k * histogram_bins + own] += per_log * part;
        if (edge + step >= to) break;
      }
    }
  }
  return by_bins;
}

// SamplePixels as histogram_tone_curve reads it: offsets that rise from 0 to
// the counts' end, one more than the samples, and bins in range.
bool well_formed(const SamplePixels& pixels, std::size_t samples) {
  if (pixels.first.size() != samples + 1 || pixels.first.front() != 0 || pixels.first.back() != pixels.counts.size())
    return false;
  if (!std::is_sorted(pixels.first.begin(), pixels.first.end())) return false;
  return std::all_of(pixels.counts.begin(), pixels.counts.end(),
                     [](const SamplePixels::Count& count) { return count.bin < SamplePixels::bins; });
}

// The threshold ratio that bounds bin k: its own, or the strictest among the
// samples holding its pixels once the strictest for ceiling_tolerance of
// them are set aside (a few dark pixels in a bright cell, or noise, would
// otherwise bind a whole bin).
double adapted_ratio(std::size_t k, std::span<const double> ratio, std::span<const double> pixels_by_bins,
                     std::vector<std::pair<double, double>>& partners) {
  partners.clear();
  double pixels = 0.0;
  for (std::size_t j = 0; j < ratio.size(); ++j) {
    const double n = pixels_by_bins[k * histogram_bins + j];
    if (n > 0.0) partners.emplace_back(ratio[j], n);
    pixels += n;
  }
  std::sort(partners.begin(), partners.end());
  double set_aside = 0.0;
  for (const auto& [r, n] : partners) {
    set_aside += n;
    if (set_aside > ceiling_tolerance * pixels) return std::min(ratio[k], r);
  }
  return ratio[k];
}

}  // namespace

std::string_view to_string(Ceiling ceiling) {
  switch (ceiling) {
    case Ceiling::human:
      return "human";
    case Ceiling::blackwell:
      return "blackwell";
    case Ceiling::linear:
      return "linear";
  }
  return "?";
}

double SamplePixels::lower_edge(int b) {
  return static_cast<double>(std::bit_cast<float>((first_bits + static_cast<std::uint32_t>(b)) << 18));
}

double human_threshold(double la) { return std::min(cone_threshold(la), rod_threshold(la)); }

double ToneCurve::world_luminance(std::size_t knot) const {
  return std::exp(log_world_min + log_world_step * static_cast<double>(knot));
}

double ToneCurve::display_luminance(double lw) const {
  if (lw != lw) return lw;
  if (!(lw > 0.0)) return 0.0;
  if (log_display.size() < 2 || !(log_world_step > 0.0)) return std::numeric_limits<double>::quiet_NaN();
  const auto last = log_display.size() - 1;
  const double t = (std::log(lw) - log_world_min) / log_world_step;
  // Below the samples the curve goes on proportionally, so 0 stays black;
  // above the brightest it stays at Ldmax, as pcond's does: what no foveal
  // sample reaches (a lamp smaller than a degree) shows as the display's
  // white, colour kept, rather than as a clipped channel.
  if (!(t > 0.0)) return std::exp(log_display.front()) * (lw / world_luminance(0));
  if (t >= static_cast<double>(last)) return std::exp(log_display.back());
  const auto k = static_cast<std::size_t>(t);
  const double f = t - static_cast<double>(k);
  return std::exp(log_display[k] + f * (log_display[k + 1] - log_display[k]));
}

namespace {

// The ceiling iteration on curve.counts and, unless it trims them away, the
// curve of what is left. `pixels_by_bins` (empty: none) also bounds each
// bin by the samples that hold its pixels.
void trim_to_ceiling(ToneCurve& curve, const HistogramCurveSettings& settings, std::span<const double> pixels_by_bins) {
  const double total = std::accumulate(curve.counts.begin(), curve.counts.end(), 0.0);
  const double tolerance = ceiling_tolerance * total;
  const double log_ldmin = std::log(settings.ldmin);
  const double display_range = std::log(settings.ldmax) - log_ldmin;
  const double bmin = curve.log_world_min;
  std::vector<double> hist = curve.counts;
  std::vector<double> world(hist.size()), display(hist.size()), ratio(hist.size());
  std::vector<std::pair<double, double>> partners;
  for (curve.passes = 0; curve.passes < max_ceiling_passes;) {
    const double t = std::accumulate(hist.begin(), hist.end(), 0.0);
    if (t < tolerance) {
      curve.adjusted = hist;
      return;
    }
    // The linear ceiling: a bin's share of the display range may not exceed
    // its share of the world's, T Δb / ΔLd.
    const double linear_ceiling = t * curve.log_world_step / display_range;
    // The slope dLd/dLw at each bin's centre, under the current curve, may
    // not exceed the ratio of the thresholds there (nor, with the pixels,
    // those where the eye adapts while it sees them).
    if (settings.ceiling != Ceiling::linear) {
      double below = 0.0;
      for (std::size_t k = 0; k < hist.size(); ++k) {
        world[k] = std::exp(bmin + (static_cast<double>(k) + 0.5) * curve.log_world_step);
        display[k] = std::exp(log_ldmin + display_range * (below + hist[k] / 2.0) / t);
        ratio[k] = threshold(settings.ceiling, display[k]) / threshold(settings.ceiling, world[k]);
        below += hist[k];
      }
    }
    double trimmed = 0.0;
    for (std::size_t k = 0; k < hist.size(); ++k) {
      double ceiling = linear_ceiling;
      if (settings.ceiling != Ceiling::linear) {
        const double bound = pixels_by_bins.empty() ? ratio[k] : adapted_ratio(k, ratio, pixels_by_bins, partners);
        ceiling *= bound * world[k] / display[k];
      }
      if (hist[k] > ceiling) {
        trimmed += hist[k] - ceiling;
        hist[k] = ceiling;
      }
    }
    ++curve.passes;
    if (trimmed < tolerance) break;
  }
  curve.adjusted = hist;
  const double t = std::accumulate(hist.begin(), hist.end(), 0.0);
  if (t < tolerance) return;
  curve.log_display.resize(histogram_bins + 1);
  double below = 0.0;
  for (std::size_t k = 0; k <= hist.size(); ++k) {
    curve.log_display[k] = log_ldmin + display_range * std::min(1.0, below / t);
    if (k < hist.size()) below += hist[k];
  }
  curve.log_display.back() = std::log(settings.ldmax);
  curve.compressed = true;
  curve.ceiling_at_cells = !pixels_by_bins.empty();
}

}  // namespace

ToneCurve histogram_tone_curve(std::span<const double> luminance, std::span<const double> weights,
                               const HistogramCurveSettings& settings, const SamplePixels& pixels) {
  if (!weights.empty() && weights.size() != luminance.size())
    throw std::invalid_argument("histogram_tone_curve: one weight per sample");
  if (!pixels.empty() && !well_formed(pixels, luminance.size()))
    throw std::invalid_argument("histogram_tone_curve: the pixels are not a table for every sample");
  if (!(settings.ldmin > 0.0 && settings.ldmin < settings.ldmax && std::isfinite(settings.ldmax)))
    throw std::invalid_argument("histogram_tone_curve: need 0 < Ldmin < Ldmax");
  ToneCurve curve;
  double bmin = std::numeric_limits<double>::infinity(), bmax = -bmin;
  std::vector<double> brightness(luminance.size(), std::numeric_limits<double>::quiet_NaN());
  for (std::size_t i = 0; i < luminance.size(); ++i) {
    const double l = luminance[i];
    if (!(l > 0.0 && std::isfinite(l))) continue;
    const double b = std::log(std::clamp(l, histogram_min_luminance, histogram_max_luminance));
    brightness[i] = b;
    bmin = std::min(bmin, b);
    bmax = std::max(bmax, b);
  }
  // A world no wider than the display needs no compression, and a curve
  // over it would stretch its contrasts: the linear mapping shows it (the
  // linear ceiling always ends there; the human one, which allows more
  // contrast where the display is dimmer than the world, need not).
  const double log_display_range = std::log(settings.ldmax) - std::log(settings.ldmin);
  if (!(bmax - bmin > log_display_range)) return curve;
  curve.log_world_min = bmin;
  curve.log_world_step = (bmax - bmin) / histogram_bins;
  curve.counts.assign(histogram_bins, 0.0);
  for (std::size_t i = 0; i < brightness.size(); ++i) {
    if (brightness[i] != brightness[i]) continue;
    const auto bin = std::min<std::size_t>(histogram_bins - 1,
                                           static_cast<std::size_t>((brightness[i] - bmin) / curve.log_world_step));
    curve.counts[bin] += weights.empty() ? 1.0 : weights[i];
  }
  const double total = std::accumulate(curve.counts.begin(), curve.counts.end(), 0.0);
  if (!(total > 0.0)) return curve;
  if (settings.ceiling != Ceiling::linear && !pixels.empty()) {
    // The cells' ceiling where some curve keeps it; where none but the
    // linear mapping does (a lamp's cells holding much of the range's
    // pixels), the pixels' own, as pcond's, which still compresses.
    ToneCurve at_cells = curve;
    trim_to_ceiling(at_cells, settings, pixels_by_bins(brightness, weights, pixels, bmin, curve.log_world_step));
    if (at_cells.compressed) return at_cells;
  }
  trim_to_ceiling(curve, settings, {});
  return curve;
}

std::vector<double> glare_veil(std::span<const double> luminance, std::span<const Vec3> directions) {
  if (luminance.size() != directions.size()) throw std::invalid_argument("glare_veil: one direction per sample");
  // The light sources: samples with a direction and a usable luminance.
  std::vector<double> x, y, z, l;
  std::vector<std::size_t> source;
  for (std::size_t j = 0; j < luminance.size(); ++j) {
    const Vec3& d = directions[j];
    const double value = luminance[j];
    if (d[0] == 0.0 && d[1] == 0.0 && d[2] == 0.0) continue;
    if (!(value >= 0.0 && std::isfinite(value))) continue;
    x.push_back(d[0]);
    y.push_back(d[1]);
    z.push_back(d[2]);
    l.push_back(value);
    source.push_back(j);
  }
  std::vector<double> veil(luminance.size(), 0.0);
  parallel::for_each_index(
      static_cast<std::int64_t>(luminance.size()),
      [&](std::int64_t index, int) {
        const Vec3& d = directions[static_cast<std::size_t>(index)];
        if (d[0] == 0.0 && d[1] == 0.0 && d[2] == 0.0) return;
        double weights = 0.0, lit = 0.0;
        const auto self = static_cast<std::size_t>(index);
        for (std::size_t j = 0; j < l.size(); ++j) {
          const double c = d[0] * x[j] + d[1] * y[j] + d[2] * z[j];
          // The sample itself, one behind (no light reaches the eye's lens
          // from there) or one in the same direction: no weight.
          const double w = source[j] != self && c > 0.0 && c < 1.0 ? c / (2.0 * (1.0 - c)) : 0.0;
          weights += w;
          lit += w * l[j];
        }
        veil[static_cast<std::size_t>(index)] = weights > 0.0 ? veil_share * lit / weights : 0.0;
      },
      64);
  return veil;
}

ToneCurveTable::ToneCurveTable(const ToneCurve& curve) {
  if (!curve.compressed) throw std::invalid_argument("ToneCurveTable: the curve is linear");
  const auto last = curve.log_display.size() - 1;
  low_ = static_cast<float>(curve.world_luminance(0));
  high_ = static_cast<float>(curve.world_luminance(last));
  low_gain_ = std::exp(curve.log_display.front()) / curve.world_luminance(0);
  high_gain_ = std::exp(curve.log_display.back()) / curve.world_luminance(last);
  base_ = std::bit_cast<std::uint32_t>(low_) >> 16;
  const std::uint32_t top = (std::bit_cast<std::uint32_t>(high_) >> 16) + 1;
  display_.resize(top - base_ + 2);
  for (std::uint32_t i = base_; i <= top; ++i)
    display_[i - base_] = curve.display_luminance(static_cast<double>(std::bit_cast<float>(i << 16)));
  display_.back() = std::exp(curve.log_display.back());
  // The gain itself is what a pixel takes: interpolating it spares the
  // rendering pass a division per pixel, and within a bin (1/128 of an
  // octave) it differs from interpolating Ld by a few parts in a million.
  gain_.resize(display_.size());
  for (std::size_t i = 0; i + 1 < display_.size(); ++i)
    gain_[i] = display_[i] / static_cast<double>(std::bit_cast<float>((base_ + static_cast<std::uint32_t>(i)) << 16));
  gain_.back() =
      display_.back() /
      static_cast<double>(std::bit_cast<float>((base_ + static_cast<std::uint32_t>(display_.size() - 1)) << 16));
}

double ToneCurveTable::gain(double lw) const {
  if (!(lw > low_)) return low_gain_;
  // Infinity keeps a finite gain and so stays full scale.
  if (lw == std::numeric_limits<double>::infinity()) return high_gain_;
  if (!(lw < high_)) return display_.back() / lw;
  const std::uint32_t bits = std::bit_cast<std::uint32_t>(static_cast<float>(lw));
  const std::size_t i = (bits >> 16) - base_;
  const double f = static_cast<double>(bits & 0xFFFFu) * (1.0 / 65536.0);
  return gain_[i] + f * (gain_[i + 1] - gain_[i]);
}

}  // namespace wardtone
