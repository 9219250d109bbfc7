// SPDX-License-Identifier: MIT
#pragma once

// The display's code tables: an implementation detail of DisplayMapper and
// its SIMD kernels, kept out of the public headers.

#include <algorithm>
#include <bit>
#include <cstdint>
#include <vector>

#include "wardtone/core/display.hpp"

namespace wardtone {

// Linear display value to code: exactly std::lround(transfer.encode(v) *
// (2^bits - 1)) for every double v in 0..1, without evaluating the transfer
// function per sample. It holds the linear value at which each code starts
// (refined to the exact double) and an index on the value's exponent and top
// mantissa bits that narrows the search to a few candidates.
class DisplayQuantiser {
 public:
  // bits: 1..16; the transfer's gamma must be finite and positive.
  // Throws std::invalid_argument otherwise.
  DisplayQuantiser(const TransferFunction& transfer, int bits);

  // The quantiser's tables as plain values, for loops that store codes
  // through byte pointers: those may alias any member, so a loop that reads
  // the tables through `this` reloads them after every store, which halved
  // the mapping's speed; a local copy of this view cannot be aliased.
  // Boundaries per index bucket that code() counts without a search: 8-bit
  // buckets hold at most 2, 16-bit ones mostly 4 or fewer.
  static constexpr std::uint32_t short_bucket = 4;

  struct Table {
    const double* code_starts;
    const std::uint16_t* bucket_first;
    int bucket_shift;
    std::uint64_t bucket_base;
    std::uint32_t max_code;  // the code of values >= 1 (the peak's code, for PQ)
    // Where no bucket holds more than one code boundary (8-bit codes of the
    // usual curves), one 64-bit word per bucket that SIMD gathers can load:
    // the code at the bucket's lower edge in the top 16 bits, and below them
    // the low `bucket_shift` bits of the boundary's double (the rest of its
    // bits are the bucket's own), or 2^bucket_shift where none lies in the
    // bucket. The code is then the edge's, plus 1 where the value's low bits
    // reach the boundary's. Null otherwise.
    const std::uint64_t* single_boundary_buckets;

    // NaN and values <= 0 give 0, values >= 1 give max_code.
    std::uint32_t code(double linear) const {
      if (!(linear > 0.0)) return 0;
      if (linear >= 1.0) return max_code;
      return clipped_code(linear);
    }
    // For a value already in 0..1 (after clip_to_display): the same code
    // without the two range tests, which mispredict on pictures whose
    // pixels clip often. 0 lands in the first bucket, below every start;
    // 1 in the last, above all but the sentinels.
    std::uint32_t clipped_code(double linear) const {
      const std::uint64_t index = std::bit_cast<std::uint64_t>(linear) >> bucket_shift;
      const std::uint64_t bucket = index > bucket_base ? index - bucket_base : 0;
      // Every code start before `first` is <= linear and every one from
      // `last` on is above it, so counting the starts <= linear among any
      // `short_bucket` from `first` on gives the code (the table is padded
      // past its end). Without branches: a data-dependent scan mispredicted
      // on every other sample. Buckets holding more boundaries (the first,
      // for steep gammas) are searched.
      const std::uint32_t first = bucket_first[bucket];
      const std::uint32_t last = bucket_first[bucket + 1];
      if (last - first > short_bucket)
        return static_cast<std::uint32_t>(std::upper_bound(code_starts + first, code_starts + last, linear) -
                                          code_starts);
      std::uint32_t code = first;
      for (std::uint32_t k = 0; k < short_bucket; ++k) code += code_starts[first + k] <= linear ? 1u : 0u;
      return code;
    }
  };
  Table table() const {
    return {code_starts_.data(), bucket_first_.data(), bucket_shift_, bucket_base_, top_code_,
            single_boundary_buckets_.empty() ? nullptr : single_boundary_buckets_.data()};
  }

  // NaN and values <= 0 give 0, values >= 1 give max_code().
  std::uint32_t code(double linear) const { return table().code(linear); }
  std::uint32_t max_code() const { return max_code_; }

 private:
  TransferFunction transfer_;
  std::uint32_t max_code_;
  std::uint32_t top_code_ = 0;               // the code of linear 1: max_code_ but for PQ below 10000 cd/m²
  std::vector<double> code_starts_;          // [q]: smallest linear value of code q + 1; +inf padding after
  std::vector<std::uint16_t> bucket_first_;  // codes below each index bucket
  std::vector<std::uint64_t> single_boundary_buckets_;  // see Table; empty when a bucket holds 2 or more
  int bucket_shift_ = 0;
  std::uint64_t bucket_base_ = 0;
};

}  // namespace wardtone
