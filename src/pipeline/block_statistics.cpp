// SPDX-License-Identifier: MIT
#include "wardtone/pipeline/block_statistics.hpp"

#include <fmt/format.h>

#include <memory>
#include <stdexcept>
#include <string>

#include "wardtone/core/errors.hpp"
#include "wardtone/operators/tone_operator.hpp"
#include "core/byte_packing.hpp"
#include "core/luminance_row.hpp"
#include "pipeline/analysis_steps.hpp"

namespace wardtone {
namespace {

// The picture's area of interest seen from a block whose top-left pixel is
// (dx, dy): LuminanceStatistics asks in the block's own coordinates.
class ShiftedArea final : public AreaOfInterest {
 public:
  ShiftedArea(std::shared_ptr<const AreaOfInterest> area, std::int64_t dx, std::int64_t dy)
      : area_(std::move(area)), dx_(dx), dy_(dy) {}
  bool contains(std::int64_t x, std::int64_t y) const override { return area_->contains(x + dx_, y + dy_); }

 private:
  std::shared_ptr<const AreaOfInterest> area_;
  std::int64_t dx_, dy_;
};

AdaptationSettings block_area(const AdaptationSettings& whole, const ImageInfo& info, std::int64_t x, std::int64_t y) {
  AdaptationSettings block = whole;
  Region region = whole.region.value_or(Region{0, 0, info.width, info.height});
  region.x -= x;
  region.y -= y;
  block.region = region;
  if (whole.area) block.area = std::make_shared<ShiftedArea>(whole.area, x, y);
  return block;
}

void refuse_more_than_one_pass(const ToneMapSettings& settings, const Mapping& start) {
  const std::string why = "needs more than statistics merged block by block; map the whole picture instead";
  if (settings.calibration) throw Unsupported("--calibrate", why);
  if (settings.gaze.fixations.size() > 1) throw Unsupported("--fixation (several points)", why);
  if (start.tone_operator->needs_scotopic()) throw Unsupported("--method " + settings.method, why);
}

constexpr std::uint32_t block_magic = 0x53425457;  // "WTBS"

constexpr const char* block_owner = "BlockStatistics::from_bytes";

}  // namespace

BlockStatistics::BlockStatistics(const ImageInfo& info, const ToneMapSettings& settings)
    : info_(info), settings_(settings), counts_(settings.adaptation, info.width, info.height) {
  analysis_steps::Start start = analysis_steps::begin(info, settings, [](const ImageInfo&) -> double {
    throw Unsupported("--calibrate", "needs a pass of its own over the whole picture; give --scale instead");
  });
  refuse_more_than_one_pass(settings, start.mapping);
  area_ = start.area.adaptation;
  weights_ = start.weights;
  start_ = std::move(start.mapping);
  counts_ = LuminanceStatistics(area_, info.width, info.height);
}

void BlockStatistics::add_block(std::int64_t x, std::int64_t y, std::int64_t width, std::span<const float> pixels) {
  const auto row_size = static_cast<std::size_t>(width) * 3;
  if (width <= 0 || pixels.empty() || pixels.size() % row_size != 0)
    throw std::invalid_argument(fmt::format("BlockStatistics: {} values are no whole number of rows of {} pixels",
                                            pixels.size(), width));
  const auto rows = static_cast<std::int64_t>(pixels.size() / row_size);
  if (x < 0 || y < 0 || width > info_.width - x || rows > info_.height - y)
    throw std::invalid_argument(fmt::format("BlockStatistics: the block {},{},{},{} is not inside the {}x{} picture",
                                            x, y, width, rows, info_.width, info_.height));
  if (second_) {
    add_second_pass_block(x, y, width, rows, pixels);
    return;
  }
  for (std::int64_t r = 0; r < rows; ++r)
    if (totals_.contains({y + r, x}))
      throw std::invalid_argument(fmt::format("BlockStatistics: row {} from column {} was added already", y + r, x));
  LuminanceStatistics block(block_area(area_, info_, x, y), width, rows);
  std::vector<double> luminance(static_cast<std::size_t>(width));
  for (std::int64_t r = 0; r < rows; ++r) {
    detail::row_luminance(pixels.subspan(static_cast<std::size_t>(r) * row_size, row_size), weights_, luminance);
    RowTotals totals;
    block.add_row(r, luminance, totals);
    totals_.emplace(std::pair{y + r, x}, totals);
  }
  counts_.merge(block);
  pixels_ += rows * width;
}

void BlockStatistics::add_second_pass_block(std::int64_t x, std::int64_t y, std::int64_t width, std::int64_t rows,
                                            std::span<const float> pixels) {
  for (std::int64_t r = 0; r < rows; ++r)
    if (second_rows_.contains({y + r, x}))
      throw std::invalid_argument(
          fmt::format("BlockStatistics: row {} from column {} was added to the second pass already", y + r, x));
  if (second_counts_) {
    LuminanceStatistics block(block_area(area_, info_, x, y), width, rows);
    block.begin_second_pass_as(counts_);
    const auto row_size = static_cast<std::size_t>(width) * 3;
    std::vector<double> luminance(static_cast<std::size_t>(width));
    for (std::int64_t r = 0; r < rows; ++r) {
      detail::row_luminance(pixels.subspan(static_cast<std::size_t>(r) * row_size, row_size), weights_,
                                    luminance);
      block.add_row_second_pass(r, luminance);
    }
    counts_.merge_second_pass(block);
  }
  for (std::int64_t r = 0; r < rows; ++r) second_rows_.insert({y + r, x});
  second_pixels_ += rows * width;
}

bool BlockStatistics::needs_second_pass() const {
  return settings_.adaptation.kind == AdaptationKind::median && !second_;
}

BlockStatistics BlockStatistics::second_pass() const {
  if (second_) throw std::logic_error("BlockStatistics::second_pass of a second pass");
  if (pixels_ != info_.width * info_.height)
    throw std::logic_error(fmt::format("BlockStatistics: the first pass holds {} of the {}x{} picture's pixels",
                                       pixels_, info_.width, info_.height));
  BlockStatistics pass = *this;
  pass.second_ = true;
  pass.second_counts_ = counts_.needs_second_pass();
  if (pass.second_counts_) pass.counts_.begin_second_pass();
  return pass;
}

void BlockStatistics::merge(const BlockStatistics& other) {
  if (other.info_.width != info_.width || other.info_.height != info_.height)
    throw std::invalid_argument(fmt::format("BlockStatistics: a {}x{} picture's statistics cannot merge into a {}x{}'s",
                                            other.info_.width, other.info_.height, info_.width, info_.height));
  if (other.second_ != second_)
    throw std::invalid_argument("BlockStatistics: a first pass and a second pass cannot merge");
  if (second_) {
    // Both are copies of one first pass; only their second passes add up.
    if (other.pixels_ != pixels_ || other.totals_.size() != totals_.size())
      throw std::invalid_argument("BlockStatistics: second passes of other first passes cannot merge");
    for (const auto& key : other.second_rows_)
      if (second_rows_.contains(key))
        throw std::invalid_argument(
            fmt::format("BlockStatistics: both second passes hold row {} from column {}", key.first, key.second));
    second_rows_.insert(other.second_rows_.begin(), other.second_rows_.end());
    if (second_counts_) counts_.merge_second_pass(other.counts_);
    second_pixels_ += other.second_pixels_;
    return;
  }
  for (const auto& [key, totals] : other.totals_)
    if (totals_.contains(key))
      throw std::invalid_argument(
          fmt::format("BlockStatistics: both hold row {} from column {}", key.first, key.second));
  totals_.insert(other.totals_.begin(), other.totals_.end());
  counts_.merge(other.counts_);
  pixels_ += other.pixels_;
}

Mapping BlockStatistics::mapping() const {
  if (pixels_ != info_.width * info_.height)
    throw std::logic_error(fmt::format("BlockStatistics: the blocks hold {} of the {}x{} picture's pixels", pixels_,
                                       info_.width, info_.height));
  if (needs_second_pass()) throw std::logic_error("BlockStatistics: --adapt median needs the second pass first");
  if (second_ && second_pixels_ != pixels_)
    throw std::logic_error(fmt::format("BlockStatistics: the second pass holds {} of the {}x{} picture's pixels",
                                       second_pixels_, info_.width, info_.height));
  LuminanceStatistics total = counts_;
  for (const auto& [key, totals] : totals_) total.add_totals(totals);
  Mapping mapping = start_;
  analysis_steps::finish(mapping, total.summary(), std::nullopt);
  return mapping;
}

std::vector<std::uint8_t> BlockStatistics::to_bytes() const {
  using packing::put;
  std::vector<std::uint8_t> out;
  put(out, block_magic);
  put(out, pixels_);
  const std::vector<std::uint8_t> counts = counts_.to_bytes();
  put(out, static_cast<std::uint64_t>(counts.size()));
  packing::put_bytes(out, counts);
  put(out, static_cast<std::uint64_t>(totals_.size()));
  for (const auto& [key, totals] : totals_) {
    put(out, key.first);
    put(out, key.second);
    put(out, totals.sum);
    put(out, totals.log_sum);
  }
  put(out, static_cast<std::uint8_t>((second_ ? 1 : 0) | (second_counts_ ? 2 : 0)));
  put(out, second_pixels_);
  put(out, static_cast<std::uint64_t>(second_rows_.size()));
  for (const auto& key : second_rows_) {
    put(out, key.first);
    put(out, key.second);
  }
  return out;
}

BlockStatistics BlockStatistics::from_bytes(const ImageInfo& info, const ToneMapSettings& settings,
                                            std::span<const std::uint8_t> bytes) {
  using packing::take;
  BlockStatistics statistics(info, settings);
  if (take<std::uint32_t>(bytes, block_owner) != block_magic)
    throw std::invalid_argument("BlockStatistics::from_bytes: not a block statistics state");
  statistics.pixels_ = take<std::int64_t>(bytes, block_owner);
  const auto counts_size = take<std::uint64_t>(bytes, block_owner);
  if (counts_size > bytes.size()) throw std::invalid_argument("BlockStatistics::from_bytes: the bytes end early");
  statistics.counts_ = LuminanceStatistics::from_bytes(statistics.area_, info.width, info.height,
                                                       bytes.first(static_cast<std::size_t>(counts_size)));
  bytes = bytes.subspan(static_cast<std::size_t>(counts_size));
  const auto rows = take<std::uint64_t>(bytes, block_owner);
  for (std::uint64_t i = 0; i < rows; ++i) {
    const auto y = take<std::int64_t>(bytes, block_owner);
    const auto x = take<std::int64_t>(bytes, block_owner);
    RowTotals totals;
    totals.sum = take<double>(bytes, block_owner);
    totals.log_sum = take<double>(bytes, block_owner);
    statistics.totals_.emplace(std::pair{y, x}, totals);
  }
  const auto second = take<std::uint8_t>(bytes, block_owner);
  statistics.second_ = (second & 1) != 0;
  statistics.second_counts_ = (second & 2) != 0;
  statistics.second_pixels_ = take<std::int64_t>(bytes, block_owner);
  const auto second_rows = take<std::uint64_t>(bytes, block_owner);
  for (std::uint64_t i = 0; i < second_rows; ++i) {
    const auto y = take<std::int64_t>(bytes, block_owner);
    const auto x = take<std::int64_t>(bytes, block_owner);
    statistics.second_rows_.insert({y, x});
  }
  if (!bytes.empty()) throw std::invalid_argument("BlockStatistics::from_bytes: bytes after the state");
  return statistics;
}

}  // namespace wardtone
