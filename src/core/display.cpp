// SPDX-License-Identifier: MIT
#include "wardtone/core/display.hpp"

#include "core/display_kernel.hpp"
#include "icc/icc_transform.hpp"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <system_error>
#include <type_traits>
#include <utility>

namespace wardtone {
namespace {

// IEC 61966-2-1 breakpoints. The decode breakpoint is the standard's
// rounded 0.04045 rather than 12.92 * 0.0031308, leaving a step of 2.3e-9
// in the decoded value there. The encode curve's two pieces miss each
// other by 3e-8 at 0.0031308 (its power piece starts slightly lower), so
// encode is not strictly monotonic there; DisplayQuantiser relies on no code
// boundary lying in that step, true for every depth from 1 to 16 bits
// (encoded 0.0404499 times 2^bits - 1 is never within 0.002 of a half).
constexpr double srgb_linear_break = 0.0031308;
constexpr double srgb_encoded_break = 0.04045;

void require_usable(const TransferFunction& transfer) {
  if (transfer.kind == TransferFunction::Kind::gamma && !(std::isfinite(transfer.gamma) && transfer.gamma > 0.0))
    throw std::invalid_argument("display gamma must be finite and positive");
  if ((transfer.kind == TransferFunction::Kind::pq || transfer.kind == TransferFunction::Kind::hlg) &&
      !(std::isfinite(transfer.peak) && transfer.peak > 0.0))
    throw std::invalid_argument("display peak must be finite and positive");
}

// The reference the quantiser must reproduce bit for bit.
std::uint32_t direct_code(const TransferFunction& transfer, double max_code, double linear) {
  return static_cast<std::uint32_t>(std::lround(transfer.encode(linear) * max_code));
}

// Mantissa bits that take part in the index, per bit depth. At 8 bits a
// bucket near 1 rarely holds more than one code boundary; at 16 bits (a few
// boundaries per bucket near 1) 12 bits measured fastest for its size
// (sRGB: 86k entries, 172 KiB), 3x faster than 11 bits, 13 only 20% more.
int index_mantissa_bits(int bits) { return bits <= 8 ? 8 : 12; }

// Index buckets below this many octaves under 1 all share the first bucket
// (which then falls back to a longer binary search), bounding the table for
// steep gammas whose first code boundary lies far below 2^-40.
constexpr int max_index_octaves = 40;

// SMPTE ST 2084's constants, as exact fractions (METHOD.md §9).
constexpr double pq_m1 = 2610.0 / 16384.0;
constexpr double pq_m2 = 2523.0 / 4096.0 * 128.0;
constexpr double pq_c1 = 3424.0 / 4096.0;
constexpr double pq_c2 = 2413.0 / 4096.0 * 32.0;
constexpr double pq_c3 = 2392.0 / 4096.0 * 32.0;
constexpr double pq_ceiling = 10000.0;  // cd/m² at signal 1

// BT.2100 HLG OETF constants.
constexpr double hlg_a = 0.17883277;
constexpr double hlg_b = 1.0 - 4.0 * hlg_a;
const double hlg_c = 0.5 - hlg_a * std::log(4.0 * hlg_a);

}  // namespace

double pq_encode(double luminance) {
  const double y = std::clamp(luminance / pq_ceiling, 0.0, 1.0);
  const double p = std::pow(y, pq_m1);
  return std::pow((pq_c1 + pq_c2 * p) / (1.0 + pq_c3 * p), pq_m2);
}

double pq_decode(double signal) {
  const double p = std::pow(std::clamp(signal, 0.0, 1.0), 1.0 / pq_m2);
  return pq_ceiling * std::pow(std::max(p - pq_c1, 0.0) / (pq_c2 - pq_c3 * p), 1.0 / pq_m1);
}

double hlg_oetf(double scene) {
  if (!(scene > 0.0)) return 0.0;
  return scene <= 1.0 / 12.0 ? std::sqrt(3.0 * scene) : hlg_a * std::log(12.0 * scene - hlg_b) + hlg_c;
}

double hlg_inverse_oetf(double signal) {
  if (!(signal > 0.0)) return 0.0;
  return signal <= 0.5 ? signal * signal / 3.0 : (std::exp((signal - hlg_c) / hlg_a) + hlg_b) / 12.0;
}

double TransferFunction::hlg_system_gamma() const { return 1.2 + 0.42 * std::log10(peak / 1000.0); }

Vec3 HlgOotf::scene_from_display(const Vec3& display) const {
  // Yd = Ys^gamma and Fd = Ys^(gamma - 1) Es give Es = Fd · Yd^((1 - gamma) / gamma).
  const double yd = weights[0] * display[0] + weights[1] * display[1] + weights[2] * display[2];
  if (!(yd > 0.0)) return {0.0, 0.0, 0.0};
  const double factor = std::pow(yd, (1.0 - gamma) / gamma);
  Vec3 scene;
  for (int c = 0; c < 3; ++c) scene[c] = std::min(display[c] * factor, 1.0);
  return scene;
}

double HlgOotf::display_luminance(const Vec3& scene) const {
  const double ys = weights[0] * scene[0] + weights[1] * scene[1] + weights[2] * scene[2];
  return ys > 0.0 ? std::pow(ys, gamma) : 0.0;
}

double TransferFunction::encode(double linear) const {
  switch (kind) {
    case Kind::srgb:
      return linear <= srgb_linear_break ? 12.92 * linear : 1.055 * std::pow(linear, 1.0 / 2.4) - 0.055;
    case Kind::gamma:
      return std::pow(linear, 1.0 / gamma);
    case Kind::pq:
      return pq_encode(linear * peak);
    case Kind::hlg:
      return hlg_oetf(linear);
    case Kind::linear:
      break;
  }
  return linear;
}

double TransferFunction::decode(double encoded) const {
  switch (kind) {
    case Kind::srgb:
      return encoded <= srgb_encoded_break ? encoded / 12.92 : std::pow((encoded + 0.055) / 1.055, 2.4);
    case Kind::gamma:
      return std::pow(encoded, gamma);
    case Kind::pq:
      return pq_decode(encoded) / peak;
    case Kind::hlg:
      return hlg_inverse_oetf(encoded);
    case Kind::linear:
      break;
  }
  return encoded;
}

std::string TransferFunction::name() const {
  switch (kind) {
    case Kind::srgb:
      return "srgb";
    case Kind::gamma: {
      // std::to_chars without a format gives the shortest text that reads
      // back as the same double, so "gamma=2.2" rather than "2.2000000000000002".
      char text[32];
      auto [end, error] = std::to_chars(text, text + sizeof text, gamma);
      if (error != std::errc()) return "gamma=?";
      return "gamma=" + std::string(text, end);
    }
    case Kind::pq:
      return "pq";
    case Kind::hlg:
      return "hlg";
    case Kind::linear:
      break;
  }
  return "linear";
}

DisplayQuantiser::DisplayQuantiser(const TransferFunction& transfer, int bits) : transfer_(transfer) {
  if (bits < 1 || bits > 16) throw std::invalid_argument("display bit depth must be 1 to 16");
  require_usable(transfer);
  max_code_ = (1u << bits) - 1u;
  const double max_code = max_code_;

  // code_starts_[q] is the smallest double whose direct code exceeds q. The
  // inverse transfer function gets within a few ulps; stepping by ulps then
  // makes it exact, relying on the direct code being monotonic in its input
  // (every step of it, pow included, is monotonic to within rounding).
  // PQ stores the peak's own code (below full scale, Ldmax < 10000): no
  // value reaches the codes above it.
  top_code_ = direct_code(transfer_, max_code, 1.0);
  code_starts_.resize(max_code_ + 1);
  std::fill(code_starts_.begin() + top_code_, code_starts_.end(), std::numeric_limits<double>::infinity());
  for (std::uint32_t q = 0; q < top_code_; ++q) {
    auto reaches = [&](double v) { return direct_code(transfer_, max_code, v) > q; };
    double start = std::clamp(transfer_.decode((q + 0.5) / max_code), 0.0, 1.0);
    int steps = 0;
    for (; !reaches(start) && steps < 64; ++steps) start = std::nextafter(start, 2.0);
    for (; start > 0.0 && reaches(std::nextafter(start, -1.0)) && steps < 128; ++steps)
      start = std::nextafter(start, -1.0);
    if (steps >= 64) {
      // The estimate was far off (an extreme gamma): bisect on the bit
      // patterns, which order non-negative doubles like their values.
      std::uint64_t below = 0;                                  // 0.0 never reaches code 1
      std::uint64_t above = std::bit_cast<std::uint64_t>(1.0);  // 1.0 reaches max_code
      while (above - below > 1) {
        std::uint64_t middle = below + (above - below) / 2;
        (reaches(std::bit_cast<double>(middle)) ? above : below) = middle;
      }
      start = std::bit_cast<double>(above);
    }
    code_starts_[q] = start;
  }
  // Sentinels that no value reaches, so that searches and counts need no
  // end check.
  code_starts_.resize(max_code_ + short_bucket + 1);
  std::fill(code_starts_.begin() + max_code_, code_starts_.end(), std::numeric_limits<double>::infinity());

  // Buckets on the leading bits of the double: equal steps in log2 of the
  // value, which follows code density far better than equal linear steps for
  // power-law curves (dense near 0, sparse near 1).
  bucket_shift_ = std::numeric_limits<double>::digits - 1 - index_mantissa_bits(bits);
  const std::uint64_t one_index = std::bit_cast<std::uint64_t>(1.0) >> bucket_shift_;
  const std::uint64_t first_start_index = std::bit_cast<std::uint64_t>(code_starts_[0]) >> bucket_shift_;
  const std::uint64_t octave = std::uint64_t{1} << index_mantissa_bits(bits);
  // A PQ peak so dim that every value takes code 0 has no start below 1.
  bucket_base_ = std::max(std::min(first_start_index, one_index), one_index - max_index_octaves * octave);
  const std::uint64_t bucket_count = one_index - bucket_base_ + 1;

  // bucket_first_[b]: the codes whose start lies at or below bucket b's
  // lower edge. Bucket 0 runs from 0 to the edge of bucket 1; the extra
  // entry closes the last bucket, the one that holds 1.0.
  bucket_first_.resize(bucket_count + 1);
  bucket_first_[0] = 0;
  for (std::uint64_t b = 1; b < bucket_count; ++b) {
    double edge = std::bit_cast<double>((bucket_base_ + b) << bucket_shift_);
    bucket_first_[b] = static_cast<std::uint16_t>(std::upper_bound(code_starts_.begin(), code_starts_.begin() + max_code_, edge) -
                                                  code_starts_.begin());
  }
  bucket_first_[bucket_count] = static_cast<std::uint16_t>(top_code_);

  // A start exactly on a bucket's upper edge counts in bucket_first for
  // the bucket below but lies in the one above, so each start's bucket
  // comes from its own bits.
  // Only 8-bit codes have a vector kernel, and the low bits of a start
  // stand for it only when the first start's bucket is bucket 0 (it is,
  // except for steep gammas, whose bucket 0 holds many).
  if (bits > 8 || (std::bit_cast<std::uint64_t>(code_starts_[0]) >> bucket_shift_) < bucket_base_) return;
  const std::uint64_t low_mask = (std::uint64_t{1} << bucket_shift_) - 1;
  auto bucket_of = [&](double start) {
    const std::uint64_t index = std::bit_cast<std::uint64_t>(start) >> bucket_shift_;
    return index > bucket_base_ ? index - bucket_base_ : 0;
  };
  std::vector<std::uint64_t> single(bucket_count);
  for (std::uint64_t b = 0; b < bucket_count; ++b) {
    const std::uint32_t first = bucket_first_[b];
    if (bucket_of(code_starts_[first + 1]) <= b) return;  // two boundaries in the bucket
    const double start = code_starts_[first];
    const std::uint64_t threshold =
        bucket_of(start) == b ? std::bit_cast<std::uint64_t>(start) & low_mask : low_mask + 1;
    single[b] = (std::uint64_t{first} << 48) | threshold;
  }
  single_boundary_buckets_ = std::move(single);
}

DisplayMapper::DisplayMapper(const Mat3& to_display_linear, const DisplayEncoding& encoding,
                             std::optional<ScotopicTerm> scotopic)
    : matrix_(to_display_linear),
      encoding_(encoding),
      quantiser_(std::make_shared<const DisplayQuantiser>(encoding.transfer, encoding.bits)),
      scotopic_(std::move(scotopic)) {
  if (encoding.clip == ClipMode::desaturate) {
    const std::optional<Vec3> weights = luminance_weights(encoding.primaries);
    if (!weights) throw std::invalid_argument("display primaries cannot define luminance weights");
    weights_ = *weights;
  }
  if (encoding.transfer.kind == TransferFunction::Kind::hlg) {
    const std::optional<Vec3> weights = luminance_weights(encoding.primaries);
    if (!weights) throw std::invalid_argument("display primaries cannot define luminance weights");
    hlg_ = HlgOotf{*weights, encoding.transfer.hlg_system_gamma()};
  }
  if (!encoding.icc_profile.empty())
    icc_ = std::make_shared<const detail::IccTransform>(encoding.icc_profile, encoding.primaries, encoding.intent,
                                                        encoding.bits);
}

std::int64_t DisplayMapper::map_row(std::span<const float> in, std::span<std::uint8_t> out) const {
  return map_row_impl(in, out);
}

std::int64_t DisplayMapper::map_row(std::span<const float> in, std::span<std::uint16_t> out) const {
  return map_row_impl(in, out);
}

template <typename Code>
std::int64_t DisplayMapper::map_row_impl(std::span<const float> in, std::span<Code> out) const {
  if (in.size() % 3 != 0 || out.size() != in.size())
    throw std::invalid_argument("display row sizes must match and hold whole pixels");
  if (quantiser_->max_code() > static_cast<std::uint32_t>(std::numeric_limits<Code>::max()))
    throw std::invalid_argument("display codes do not fit the output sample type");
  // Decided once per row, so that the plain loop is the one it always was.
  if (icc_) return map_pixels_icc(in, out);
  if (hlg_) return scotopic_ ? map_pixels<true, true>(in, out) : map_pixels<false, true>(in, out);
  return scotopic_ ? map_pixels<true, false>(in, out) : map_pixels<false, false>(in, out);
}

template <bool with_scotopic, bool with_hlg, typename Code>
std::int64_t DisplayMapper::map_pixels(std::span<const float> in, std::span<Code> out) const {
  // Locals, not members: see DisplayQuantiser::Table.
  const detail::MappingSettings settings{matrix_, quantiser_->table(), encoding_.clip, hlg_ ? &*hlg_ : nullptr,
                                         weights_};
  const std::size_t pixels = in.size() / 3;
  if constexpr (!with_scotopic && !with_hlg && std::is_same_v<Code, std::uint8_t>) {
    if (detail::avx2_kernel_available() && settings.quantiser.single_boundary_buckets)
      return detail::avx512_kernel_available() ? detail::map_pixels_avx512(settings, in.data(), out.data(), pixels)
                                               : detail::map_pixels_avx2(settings, in.data(), out.data(), pixels);
  }
  const ScotopicTerm* scotopic = with_scotopic ? &*scotopic_ : nullptr;
  std::int64_t clipped = 0;
  for (std::size_t i = 0; i < pixels; ++i) clipped += detail::map_pixel<with_scotopic, with_hlg>(settings, scotopic, &in[3 * i], &out[3 * i]);
  return clipped;
}

// Linear values beyond this many times the peak all show as the peak (or
// as black): bounded so that float arithmetic in Little CMS stays finite.
namespace {
constexpr double working_limit = 1e6;
}  // namespace

template <typename Code>
std::int64_t DisplayMapper::map_pixels_icc(std::span<const float> in, std::span<Code> out) const {
  // The matrix, rods and clipping as for any display, then Little CMS for
  // the curves and the device's own colorimetry, one row at a time.
  std::vector<float> linear(in.size());
  std::int64_t clipped = 0;
  const Mat3& m = matrix_;
  for (std::size_t i = 0; i < in.size(); i += 3) {
    const double r = in[i], g = in[i + 1], b = in[i + 2];
    Vec3 d{display_channel(m[0], r, g, b), display_channel(m[1], r, g, b), display_channel(m[2], r, g, b)};
    if (scotopic_) {
      const double rods = scotopic_->display_value(r, g, b);
      for (double& v : d) v += rods;
    }
    clipped += clipped_high(d, encoding_.clip, weights_) ? 1 : 0;
    if (encoding_.clip != ClipMode::channel) {
      d = clip_to_display(d, encoding_.clip, weights_);
    } else {
      // The device clamps each of its own channels (Little CMS saturates the
      // codes), which is the method's channel clip on this display; the
      // working space's channels are not the display's. Only what no
      // transform can take is settled here: NaN is 0, infinities the
      // working range's ends.
      for (double& v : d)
        v = v > -working_limit ? (v < working_limit ? v : working_limit) : (v != v ? 0.0 : -working_limit);
    }
    for (int c = 0; c < 3; ++c) linear[i + static_cast<std::size_t>(c)] = static_cast<float>(d[c]);
  }
  icc_->apply(linear.data(), out.data(), in.size() / 3);
  return clipped;
}

}  // namespace wardtone
