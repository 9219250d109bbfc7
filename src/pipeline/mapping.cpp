// SPDX-License-Identifier: MIT
#include "wardtone/pipeline/mapping.hpp"

#include <fmt/format.h>

#include <stdexcept>

namespace wardtone {

std::optional<double> Mapping::factor(std::string_view name) const {
  for (const auto& [key, value] : factors)
    if (key == name) return value;
  return std::nullopt;
}

std::string Mapping::description() const {
  std::string text = fmt::format("{}: Lwa={:.6g} cd/m2 ({}), Ldmax={:.6g} cd/m2, Lda={:.6g} cd/m2, ",
                                 tone_operator ? tone_operator->title() : "?", lwa,
                                 to_string(settings.adaptation.kind), ldmax, lda);
  for (const auto& [key, value] : factors) text += fmt::format("{}={:.6g}, ", key, value);
  text += fmt::format("scale={:.6g}, encode={}, bits={}, clip={}", scale, encoding.transfer.name(), encoding.bits,
                      clip_mode_name(encoding.clip));
  return text;
}

std::vector<std::pair<std::string, std::string>> Mapping::attributes() const {
  return {{"wardtone_Lwa", fmt::format("{:.9g}", lwa)},
          {"wardtone_Ldmax", fmt::format("{:.9g}", ldmax)},
          {"wardtone_Lda", fmt::format("{:.9g}", lda)},
          {"wardtone_n", fmt::format("{:.9g}", n)},
          {"wardtone_encoding", encoding.transfer.name()}};
}

void apply_operator(Mapping& mapping, const OperatorInput& input) {
  if (mapping.tone_operator == nullptr) throw std::logic_error("apply_operator: the mapping has no operator");
  const OperatorFactors factors = mapping.tone_operator->factors(input);
  mapping.lwa = input.lwa;
  mapping.lwa_scotopic = input.lwa_scotopic;
  mapping.ldmax = input.ldmax;
  mapping.lda = input.lda;
  mapping.m = factors.m;
  mapping.n = factors.m / input.ldmax;
  mapping.factors = factors.report;
  mapping.curve = factors.curve;
  if (mapping.settings.clip_by_method) mapping.encoding.clip = mapping.settings.encoding.clip = factors.clip;
  mapping.ldmin = input.ldmin;
  mapping.to_display = display_matrix(mapping.info, mapping.n, mapping.encoding.primaries);
  mapping.scotopic.reset();
  if (factors.rod_m > 0.0)
    mapping.scotopic = ScotopicTerm{absolute_xyz_matrix(mapping.info), factors.rod_m / input.ldmax};
}

Mapping Mapping::with_adaptation(double other_lwa, std::optional<double> other_lwa_scotopic) const {
  Mapping other = *this;
  OperatorInput input{other_lwa, ldmax, lda, settings.adaptation.kind, &luminance, std::nullopt};
  input.foveal = foveal.get();
  input.ldmin = ldmin;
  input.ceiling = settings.visibility.ceiling;
  if (tone_operator && tone_operator->needs_scotopic()) {
    // The rods' adaptation follows the cones' where it was not measured:
    // the same scotopic-to-photopic ratio as this mapping's.
    const double ratio = lwa > 0.0 && lwa_scotopic ? *lwa_scotopic / lwa : 1.0;
    input.lwa_scotopic = other_lwa_scotopic ? *other_lwa_scotopic : other_lwa * ratio;
  }
  apply_operator(other, input);
  return other;
}

Vec3 absolute_luminance_weights(const ImageInfo& info) {
  auto weights = luminance_weights(info.primaries);
  if (!weights) throw std::logic_error("reader delivered unusable primaries");
  return {(*weights)[0] * info.to_absolute[0], (*weights)[1] * info.to_absolute[1],
          (*weights)[2] * info.to_absolute[2]};
}

Mat3 absolute_xyz_matrix(const ImageInfo& info) {
  auto to_xyz = rgb_to_xyz(info.primaries);
  if (!to_xyz) throw std::logic_error("reader delivered unusable primaries");
  return multiply(*to_xyz, diagonal(info.to_absolute));
}

Mat3 display_matrix(const ImageInfo& info, double n, const Primaries& display) {
  auto to_srgb = rgb_to_rgb(info.primaries, display);
  if (!to_srgb) throw std::logic_error("reader delivered unusable primaries, or the display's are unusable");
  Mat3 matrix = multiply(*to_srgb, diagonal(info.to_absolute));
  for (auto& row : matrix)
    for (double& entry : row) entry *= n;
  return matrix;
}

}  // namespace wardtone
