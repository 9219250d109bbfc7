// SPDX-License-Identifier: MIT
// Edit distance written here: CLI11 2.1 suggests nothing, and no Debian C++
// library offers the dozen lines for it.
#include "option_suggestion.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstddef>

#include "wardtone/core/errors.hpp"

namespace wardtone::app {
namespace {

// Optimal string alignment distance: insertions, deletions, substitutions
// and swaps of neighbours ("--lmdax") each cost 1.
std::size_t distance(const std::string& a, const std::string& b) {
  std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
  for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i)
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[a.size()][b.size()];
}

// Every name an option answers to, for suggestions.
std::vector<std::string> option_names(const CLI::App& cli) {
  std::vector<std::string> names;
  for (const CLI::Option* option : cli.get_options()) {
    if (option->get_group().empty()) continue;
    for (const std::string& name : option->get_lnames()) names.push_back("--" + name);
    for (const std::string& name : option->get_snames()) names.push_back("-" + name);
  }
  return names;
}

}  // namespace

std::optional<std::string> closest_option(const std::string& unknown, const std::vector<std::string>& known) {
  const std::string name = unknown.substr(0, unknown.find('='));
  const std::size_t letters = name.size() - std::min<std::size_t>(name.find_first_not_of('-'), name.size());
  const std::size_t limit = std::clamp<std::size_t>(letters / 3, 1, 3);
  std::optional<std::string> best;
  std::size_t best_distance = limit + 1;
  std::vector<std::string> extensions;
  for (const std::string& option : known) {
    const std::size_t d = distance(name, option);
    if (d < best_distance) {
      best_distance = d;
      best = option;
    }
    if (name.size() > 2 && option.rfind(name, 0) == 0) extensions.push_back(option);
  }
  if (best) return best;
  if (extensions.size() == 1) return extensions.front();
  return std::nullopt;
}

void refuse_unknown_options(const CLI::App& cli, const std::string& help) {
  const std::vector<std::string> extras = cli.remaining();
  if (extras.empty()) return;
  for (const std::string& extra : extras) {
    if (extra.size() < 2 || extra[0] != '-') continue;
    const std::optional<std::string> suggestion = closest_option(extra, option_names(cli));
    const std::string guess = suggestion ? fmt::format("; did you mean {}?", *suggestion) : std::string();
    throw UsageError("", fmt::format("unknown option {}{} (see {})", extra, guess, help));
  }
  throw UsageError("", fmt::format("unexpected argument {} (see {})", extras.front(), help));
}

}  // namespace wardtone::app
