// SPDX-License-Identifier: MIT
#include "wardtone/core/adaptation.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cfloat>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <memory>
#include <new>
#include <numbers>
#include <stdexcept>
#include <tuple>
#include <utility>

#include "core/byte_packing.hpp"
#include "core/row_statistics.hpp"

namespace wardtone {
namespace {

using detail::beyond_float_bin;
using detail::beyond_float_key;
using detail::beyond_float_shift;
using detail::beyond_float_start;
using detail::float_key;

// Non-negative floats order like their bit patterns, so the high 16 bits of
// the pattern make a logarithmic histogram of 32,640 bins and the low 16 bits
// pick the exact value inside a bin.
constexpr std::size_t coarse_bins = 0x8000;
constexpr std::size_t fine_bins = 0x10000;

// The luminance a key stands for: the float itself, or beyond float range
// the middle of the key's span of doubles (within 1 part in 16,000).
double key_value(std::uint32_t key) {
  if (key < beyond_float_key) return static_cast<double>(std::bit_cast<float>(key));
  const std::uint64_t offset = static_cast<std::uint64_t>(key - beyond_float_key) << beyond_float_shift;
  return std::bit_cast<double>(beyond_float_start + offset + (std::uint64_t{1} << (beyond_float_shift - 1)));
}

// [start, start + length) clipped to [0, size), computed without overflow:
// a region comes from the user and may hold any int64_t.
std::pair<std::int64_t, std::int64_t> clipped_span(std::int64_t start, std::int64_t length, std::int64_t size) {
  if (length <= 0 || size <= 0 || start >= size) return {0, 0};
  if (start < 0) {
    const std::int64_t end = start + length;  // opposite signs: cannot overflow
    return end <= 0 ? std::pair<std::int64_t, std::int64_t>{0, 0} : std::pair{std::int64_t{0}, std::min(end, size)};
  }
  return {start, start + std::min(length, size - start)};
}

// The sum of the float values in coarse bin `bin`: with the bin's exponent
// fixed, value = bin start + low 16 bits * the float's ulp in that binade.
// Beyond float range a bin spans 8 binades and the value is not linear in
// the key: there the pixels count as equal at the value of their mean key,
// an estimate (the walk that uses it takes a bin's pixels as equal anyway).
double coarse_bin_sum(std::uint32_t bin, std::uint64_t count, std::uint64_t fraction_sum) {
  if (bin >= beyond_float_bin)
    return static_cast<double>(count) * key_value((bin << 16) | static_cast<std::uint32_t>(fraction_sum / count));
  const double start = static_cast<double>(std::bit_cast<float>(bin << 16));
  const int exponent_field = static_cast<int>(bin >> 7);  // the bin's 8 exponent bits
  const double ulp = std::ldexp(1.0, std::max(exponent_field, 1) - 150);
  return static_cast<double>(count) * start + static_cast<double>(fraction_sum) * ulp;
}

}  // namespace

std::string to_string(AdaptationKind kind) {
  switch (kind) {
    case AdaptationKind::mean: return "mean";
    case AdaptationKind::logmean: return "logmean";
    case AdaptationKind::median: return "median";
    case AdaptationKind::fixed: return "fixed";
  }
  return "?";
}

// coarse_bins counters that start at zero without being written: calloc
// leaves a fresh mapping alone (the kernel's zero pages until used), so the
// statistic of a small picture touches a few pages, not 256 KiB a table (and
// a pass holds several: the set, its state before the pass, a copy a
// thread). The bins in use are kept as a range, which copies, merges and
// walks stay within, so nothing reads or writes the rest.
class CoarseTable {
 public:
  CoarseTable() : bins_(allocate()) {}
  CoarseTable(const CoarseTable& other) : bins_(allocate()), begin_(other.begin_), end_(other.end_) {
    if (begin_ < end_) std::copy(other.bins_.get() + begin_, other.bins_.get() + end_, bins_.get() + begin_);
  }
  CoarseTable& operator=(const CoarseTable& other) {
    if (this != &other) *this = CoarseTable(other);
    return *this;
  }
  CoarseTable(CoarseTable&&) noexcept = default;
  CoarseTable& operator=(CoarseTable&&) noexcept = default;

  std::uint64_t* data() { return bins_.get(); }
  std::uint64_t& operator[](std::size_t bin) { return bins_[bin]; }
  std::uint64_t operator[](std::size_t bin) const { return bins_[bin]; }
  // Bins [first, last] may have been written through data() or [].
  void used(std::size_t first, std::size_t last) {
    begin_ = std::min(begin_, first);
    end_ = std::max(end_, last + 1);
  }
  // Every bin outside [begin, end) is 0.
  std::size_t begin() const { return begin_; }
  std::size_t end() const { return std::max(begin_, end_); }

 private:
  struct Free {
    void operator()(std::uint64_t* bins) const { std::free(bins); }
  };
  static std::unique_ptr<std::uint64_t[], Free> allocate() {
    auto* bins = static_cast<std::uint64_t*>(std::calloc(coarse_bins, sizeof(std::uint64_t)));
    if (bins == nullptr) throw std::bad_alloc();
    return std::unique_ptr<std::uint64_t[], Free>(bins);
  }
  std::unique_ptr<std::uint64_t[], Free> bins_;
  std::size_t begin_ = coarse_bins, end_ = 0;
};

struct LuminanceStatistics::State {
  AdaptationSettings settings;
  std::int64_t width = 0, height = 0;
  std::int64_t area_x0 = 0, area_x1 = 0, area_y0 = 0, area_y1 = 0;
  double exclude_above = std::numeric_limits<double>::infinity();

  std::int64_t pixels = 0, positive = 0, invalid = 0, too_large = 0, excluded = 0;
  double sum = 0.0, log_sum = 0.0;
  double min = std::numeric_limits<double>::infinity();
  double max = -std::numeric_limits<double>::infinity();
  CoarseTable coarse_counts;
  // Sum of the low 16 bits of the float patterns in each bin: inside a bin
  // the float value is linear in those bits, so the bin's sum of values
  // follows exactly from the count and this integer (see bin_sum), with no
  // floating-point sum whose result would depend on the order of the rows.
  CoarseTable coarse_fraction_sums;
  void bins_used(std::size_t first, std::size_t last) {
    coarse_counts.used(first, last);
    coarse_fraction_sums.used(first, last);
  }

  // Second pass (median): the bins that hold the two middle ranks.
  bool second_pass = false;
  std::array<std::uint32_t, 2> middle_bin{};
  std::array<std::uint64_t, 2> rank_in_bin{};
  std::array<std::vector<std::uint64_t>, 2> fine_counts;

  // Row y goes through the whole-row kernel.
  bool takes_whole(std::int64_t y, std::span<const double> luminance) const;
  // A row's sums into the state, its order-dependent totals to `totals`.
  void finish_row(detail::RowSums& sums, RowTotals& totals);

  // Every pixel of every row counts, but for the invalid ones: no region,
  // no area, nothing excluded.
  bool whole_rows() const {
    return area_x0 == 0 && area_x1 == width && area_y0 == 0 && area_y1 == height && !settings.area &&
           exclude_above == std::numeric_limits<double>::infinity();
  }

  // The state is read into locals first: the visitors store into the
  // uint64_t bins, which the compiler must assume may alias any int64_t
  // member, so members read in the loop were reloaded after every store.
  template <typename Visit>
  void for_each_area_pixel(std::int64_t y, std::span<const double> luminance, Visit&& visit) {
    const bool row_in_area = y >= area_y0 && y < area_y1;
    const std::int64_t row_width = width, x0 = area_x0, x1 = area_x1;
    const double threshold = exclude_above;
    const auto* area = settings.area ? &*settings.area : nullptr;
    std::int64_t invalid_here = 0, too_large_here = 0, excluded_here = 0;
    for (std::int64_t x = 0; x < row_width; ++x) {
      double value = luminance[static_cast<std::size_t>(x)];
      if (!detail::counts_in_statistic(value, invalid_here, too_large_here)) continue;
      if (!row_in_area || x < x0 || x >= x1) continue;
      if (area && !area->contains(x, y)) continue;
      if (value >= threshold) {
        ++excluded_here;
        continue;
      }
      visit(value);
    }
    if (!second_pass) {
      invalid += invalid_here;
      too_large += too_large_here;
      excluded += excluded_here;
    }
  }
};

LuminanceStatistics::LuminanceStatistics(const AdaptationSettings& settings, std::int64_t width, std::int64_t height)
    : state_(std::make_unique<State>()) {
  State& s = *state_;
  s.settings = settings;
  s.width = width;
  s.height = height;
  const Region area = settings.region.value_or(Region{0, 0, width, height});
  std::tie(s.area_x0, s.area_x1) = clipped_span(area.x, area.width, width);
  std::tie(s.area_y0, s.area_y1) = clipped_span(area.y, area.height, height);
  if (settings.exclude_above) s.exclude_above = *settings.exclude_above;
}

LuminanceStatistics::LuminanceStatistics(const LuminanceStatistics& other)
    : state_(std::make_unique<State>(*other.state_)) {}
LuminanceStatistics& LuminanceStatistics::operator=(const LuminanceStatistics& other) {
  state_ = std::make_unique<State>(*other.state_);
  return *this;
}
LuminanceStatistics::LuminanceStatistics(LuminanceStatistics&&) noexcept = default;
LuminanceStatistics& LuminanceStatistics::operator=(LuminanceStatistics&&) noexcept = default;
LuminanceStatistics::~LuminanceStatistics() = default;

void LuminanceStatistics::add_row(std::int64_t y, std::span<const double> luminance) {
  RowTotals totals;
  add_row(y, luminance, totals);
  add_totals(totals);
}

namespace {

// A row's sums, its minimum and maximum its own.
detail::RowSums start_row(CoarseTable& counts, CoarseTable& fraction_sums) {
  detail::RowSums sums;
  sums.counts = counts.data();
  sums.fraction_sums = fraction_sums.data();
  return sums;
}

// Zeros of both signs are equal, and which one a minimum or maximum keeps
// must not depend on the order in which rows, or the threads' parts of the
// picture, come together (it reached --report as "lum_min": -0.0 in one
// run of 25 and 0.0 in the others): -0.0 for the minimum, +0.0 for the
// maximum. Within a row the order is the row's own, and std::min keeps the
// first of equal values.
double joined_min(double a, double b) { return b < a || (b == a && std::signbit(b)) ? b : a; }
double joined_max(double a, double b) { return b > a || (b == a && !std::signbit(b)) ? b : a; }

}  // namespace

bool LuminanceStatistics::State::takes_whole(std::int64_t y, std::span<const double> luminance) const {
  return whole_rows() && static_cast<std::int64_t>(luminance.size()) == width && y >= 0 && y < height &&
         detail::statistics_kernel_available();
}

void LuminanceStatistics::State::finish_row(detail::RowSums& sums, RowTotals& totals) {
  sums.flush_log();
  // Keys order like luminances: the row's counts lie between the bins of
  // the minimum and the maximum.
  if (sums.pixels > 0) bins_used(float_key(sums.min) >> 16, float_key(sums.max) >> 16);
  pixels += sums.pixels;
  positive += sums.positive;
  min = joined_min(min, sums.min);
  max = joined_max(max, sums.max);
  totals = {sums.sum, sums.log_sum + static_cast<double>(sums.exponent_sum) * std::numbers::ln2};
}

void LuminanceStatistics::add_row(std::int64_t y, std::span<const double> luminance, RowTotals& totals) {
  State& s = *state_;
  if (s.second_pass) throw std::logic_error("LuminanceStatistics::add_row after begin_second_pass");
  detail::RowSums sums = start_row(s.coarse_counts, s.coarse_fraction_sums);
  if (s.takes_whole(y, luminance)) {
    detail::add_whole_row_avx2(sums, luminance.data(), luminance.size(), s.invalid, s.too_large);
  } else {
    s.for_each_area_pixel(y, luminance, [&sums](double value) { sums.add(value); });
  }
  s.finish_row(sums, totals);
}

void LuminanceStatistics::add_two_rows(std::int64_t y, std::span<const double> first, std::span<const double> second,
                                       RowTotals& first_totals, RowTotals& second_totals) {
  State& s = *state_;
  if (s.second_pass) throw std::logic_error("LuminanceStatistics::add_two_rows after begin_second_pass");
  if (!s.takes_whole(y, first) || !s.takes_whole(y + 1, second)) {
    add_row(y, first, first_totals);
    add_row(y + 1, second, second_totals);
    return;
  }
  detail::RowSums first_sums = start_row(s.coarse_counts, s.coarse_fraction_sums);
  detail::RowSums second_sums = start_row(s.coarse_counts, s.coarse_fraction_sums);
  detail::add_two_whole_rows_avx2(first_sums, first.data(), second_sums, second.data(), first.size(), s.invalid,
                                  s.too_large);
  s.finish_row(first_sums, first_totals);
  s.finish_row(second_sums, second_totals);
}

void LuminanceStatistics::add_totals(const RowTotals& totals) {
  state_->sum += totals.sum;
  state_->log_sum += totals.log_sum;
}

void LuminanceStatistics::merge(const LuminanceStatistics& other) {
  State& s = *state_;
  const State& o = *other.state_;
  s.pixels += o.pixels;
  s.positive += o.positive;
  s.invalid += o.invalid;
  s.too_large += o.too_large;
  s.excluded += o.excluded;
  s.sum += o.sum;
  s.log_sum += o.log_sum;
  s.min = joined_min(s.min, o.min);
  s.max = joined_max(s.max, o.max);
  for (std::size_t bin = o.coarse_counts.begin(); bin < o.coarse_counts.end(); ++bin) {
    s.coarse_counts[bin] += o.coarse_counts[bin];
    s.coarse_fraction_sums[bin] += o.coarse_fraction_sums[bin];
  }
  if (o.coarse_counts.begin() < o.coarse_counts.end())
    s.bins_used(o.coarse_counts.begin(), o.coarse_counts.end() - 1);
}

bool LuminanceStatistics::needs_second_pass() const {
  return state_->settings.kind == AdaptationKind::median && state_->pixels > 0;
}

void LuminanceStatistics::begin_second_pass() {
  State& s = *state_;
  if (s.pixels == 0) throw std::logic_error("LuminanceStatistics: no pixels for a median");
  const std::array<std::uint64_t, 2> ranks{static_cast<std::uint64_t>((s.pixels - 1) / 2),
                                           static_cast<std::uint64_t>(s.pixels / 2)};
  for (std::size_t which = 0; which < 2; ++which) {
    std::uint64_t before = 0;
    auto bin = static_cast<std::uint32_t>(s.coarse_counts.begin());
    while (before + s.coarse_counts[bin] <= ranks[which]) before += s.coarse_counts[bin++];
    s.middle_bin[which] = bin;
    s.rank_in_bin[which] = ranks[which] - before;
    s.fine_counts[which].assign(fine_bins, 0);
  }
  s.second_pass = true;
}

void LuminanceStatistics::add_row_second_pass(std::int64_t y, std::span<const double> luminance) {
  State& s = *state_;
  if (!s.second_pass) throw std::logic_error("LuminanceStatistics::add_row_second_pass before begin_second_pass");
  s.for_each_area_pixel(y, luminance, [&s](double value) {
    std::uint32_t key = float_key(value);
    for (std::size_t which = 0; which < 2; ++which)
      if ((key >> 16) == s.middle_bin[which]) ++s.fine_counts[which][key & 0xFFFF];
  });
}

void LuminanceStatistics::begin_second_pass_as(const LuminanceStatistics& whole) {
  State& s = *state_;
  const State& w = *whole.state_;
  if (!w.second_pass) throw std::logic_error("LuminanceStatistics::begin_second_pass_as: the whole did not begin it");
  s.middle_bin = w.middle_bin;
  s.rank_in_bin = w.rank_in_bin;
  for (auto& counts : s.fine_counts) counts.assign(fine_bins, 0);
  s.second_pass = true;
}

void LuminanceStatistics::merge_second_pass(const LuminanceStatistics& other) {
  State& s = *state_;
  for (std::size_t which = 0; which < 2; ++which)
    for (std::size_t bin = 0; bin < fine_bins; ++bin) s.fine_counts[which][bin] += other.state_->fine_counts[which][bin];
}

LuminanceSummary LuminanceStatistics::summary() const {
  const State& s = *state_;
  LuminanceSummary summary;
  summary.pixels = s.pixels;
  summary.positive_pixels = s.positive;
  summary.invalid_pixels = s.invalid;
  summary.too_large_pixels = s.too_large;
  summary.excluded_pixels = s.excluded;
  if (s.pixels == 0) return summary;
  summary.min = s.min;
  summary.max = s.max;
  summary.mean = s.sum / static_cast<double>(s.pixels);
  summary.logmean = s.positive > 0 ? std::exp(s.log_sum / static_cast<double>(s.positive)) : 0.0;

  if (s.second_pass) {
    std::array<double, 2> middle{};
    for (std::size_t which = 0; which < 2; ++which) {
      std::uint64_t before = 0;
      std::uint32_t fine = 0;
      while (before + s.fine_counts[which][fine] <= s.rank_in_bin[which]) before += s.fine_counts[which][fine++];
      middle[which] = key_value((s.middle_bin[which] << 16) | fine);
    }
    summary.median = 0.5 * (middle[0] + middle[1]);
  }

  // Walk down from the brightest bin until half of the sum is reached; inside
  // the last bin the pixels are taken as equal (the bins are 0.8% wide).
  if (s.sum > 0.0) {
    // Half of the histogram's own sum, not of s.sum: beyond float range the
    // bins hold estimates (coarse_bin_sum), and the walk must reach half
    // of what the bins hold. No sum can overflow: every value is at most
    // max_statistic_luminance.
    double bins_total = 0.0;
    for (std::size_t bin = s.coarse_counts.begin(); bin < s.coarse_counts.end(); ++bin)
      if (s.coarse_counts[bin] != 0)
        bins_total += coarse_bin_sum(static_cast<std::uint32_t>(bin), s.coarse_counts[bin], s.coarse_fraction_sums[bin]);
    const double half = 0.5 * bins_total;
    double accumulated = 0.0;
    double pixels_taken = 0.0;
    for (std::size_t bin = s.coarse_counts.end(); bin-- > s.coarse_counts.begin();) {
      if (s.coarse_counts[bin] == 0) continue;
      double bin_sum = coarse_bin_sum(static_cast<std::uint32_t>(bin), s.coarse_counts[bin], s.coarse_fraction_sums[bin]);
      double bin_count = static_cast<double>(s.coarse_counts[bin]);
      if (accumulated + bin_sum >= half) {
        pixels_taken += bin_sum > 0.0 ? (half - accumulated) / (bin_sum / bin_count) : bin_count;
        break;
      }
      accumulated += bin_sum;
      pixels_taken += bin_count;
    }
    summary.half_sum_pixel_fraction = pixels_taken / static_cast<double>(s.pixels);
  }
  return summary;
}

namespace {

// "WTLS" and a version: bytes from another build's layout are refused.
constexpr std::uint32_t statistics_magic = 0x534C5457;
constexpr std::uint32_t statistics_version = 2;

constexpr const char* statistics_owner = "LuminanceStatistics::from_bytes";

}  // namespace

std::vector<std::uint8_t> LuminanceStatistics::to_bytes() const {
  using packing::put;
  const State& s = *state_;
  std::vector<std::uint8_t> out;
  put(out, statistics_magic);
  put(out, statistics_version);
  for (std::int64_t count : {s.pixels, s.positive, s.invalid, s.too_large, s.excluded}) put(out, count);
  for (double value : {s.sum, s.log_sum, s.min, s.max}) put(out, value);
  // Only the bins that hold pixels: a picture fills a few hundred of 32,768.
  std::uint32_t filled = 0;
  for (std::size_t bin = s.coarse_counts.begin(); bin < s.coarse_counts.end(); ++bin)
    filled += s.coarse_counts[bin] != 0 ? 1 : 0;
  put(out, filled);
  for (std::size_t bin = s.coarse_counts.begin(); bin < s.coarse_counts.end(); ++bin) {
    if (s.coarse_counts[bin] == 0) continue;
    put(out, static_cast<std::uint32_t>(bin));
    put(out, s.coarse_counts[bin]);
    put(out, s.coarse_fraction_sums[bin]);
  }
  // The second pass: its bins (a block's come from the whole picture's, not
  // from its own counts) and its counts.
  put(out, static_cast<std::uint8_t>(s.second_pass ? 1 : 0));
  if (s.second_pass) {
    for (std::size_t which = 0; which < 2; ++which) {
      put(out, s.middle_bin[which]);
      put(out, s.rank_in_bin[which]);
    }
    for (const auto& counts : s.fine_counts) {
      const auto used =
          static_cast<std::uint32_t>(std::count_if(counts.begin(), counts.end(), [](std::uint64_t c) { return c != 0; }));
      put(out, used);
      for (std::size_t bin = 0; bin < fine_bins; ++bin) {
        if (counts[bin] == 0) continue;
        put(out, static_cast<std::uint32_t>(bin));
        put(out, counts[bin]);
      }
    }
  }
  return out;
}

LuminanceStatistics LuminanceStatistics::from_bytes(const AdaptationSettings& settings, std::int64_t width,
                                                    std::int64_t height, std::span<const std::uint8_t> bytes) {
  using packing::take;
  LuminanceStatistics statistics(settings, width, height);
  State& s = *statistics.state_;
  const auto magic = take<std::uint32_t>(bytes, statistics_owner);
  if (magic != statistics_magic || take<std::uint32_t>(bytes, statistics_owner) != statistics_version)
    throw std::invalid_argument("LuminanceStatistics::from_bytes: not a statistics state of this version");
  for (std::int64_t* count : {&s.pixels, &s.positive, &s.invalid, &s.too_large, &s.excluded})
    *count = take<std::int64_t>(bytes, statistics_owner);
  for (double* value : {&s.sum, &s.log_sum, &s.min, &s.max}) *value = take<double>(bytes, statistics_owner);
  const auto filled = take<std::uint32_t>(bytes, statistics_owner);
  for (std::uint32_t i = 0; i < filled; ++i) {
    const auto bin = take<std::uint32_t>(bytes, statistics_owner);
    if (bin >= coarse_bins) throw std::invalid_argument("LuminanceStatistics::from_bytes: a bin out of range");
    s.coarse_counts[bin] = take<std::uint64_t>(bytes, statistics_owner);
    s.coarse_fraction_sums[bin] = take<std::uint64_t>(bytes, statistics_owner);
    s.bins_used(bin, bin);
  }
  if (take<std::uint8_t>(bytes, statistics_owner) != 0) {
    for (std::size_t which = 0; which < 2; ++which) {
      s.middle_bin[which] = take<std::uint32_t>(bytes, statistics_owner);
      s.rank_in_bin[which] = take<std::uint64_t>(bytes, statistics_owner);
      if (s.middle_bin[which] >= coarse_bins)
        throw std::invalid_argument("LuminanceStatistics::from_bytes: a bin out of range");
      s.fine_counts[which].assign(fine_bins, 0);
    }
    s.second_pass = true;
    for (auto& counts : s.fine_counts) {
      const auto used = take<std::uint32_t>(bytes, statistics_owner);
      for (std::uint32_t i = 0; i < used; ++i) {
        const auto bin = take<std::uint32_t>(bytes, statistics_owner);
        if (bin >= fine_bins) throw std::invalid_argument("LuminanceStatistics::from_bytes: a bin out of range");
        counts[bin] = take<std::uint64_t>(bytes, statistics_owner);
      }
    }
  }
  if (!bytes.empty()) throw std::invalid_argument("LuminanceStatistics::from_bytes: bytes after the state");
  return statistics;
}

double world_adaptation(const AdaptationSettings& settings, const LuminanceSummary& summary) {
  switch (settings.kind) {
    case AdaptationKind::mean: return summary.mean;
    case AdaptationKind::logmean: return summary.logmean;
    case AdaptationKind::median:
      if (!summary.median) throw std::logic_error("world_adaptation: the median needs the second pass");
      return *summary.median;
    case AdaptationKind::fixed: return settings.fixed_luminance;
  }
  return summary.mean;
}

}  // namespace wardtone
