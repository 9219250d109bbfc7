// SPDX-License-Identifier: MIT
// --html with --sequence: one page with the adaptation plot, a filmstrip of
// the frames as mapped and a row per frame, its numbers the report's.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <string>

#include "support/command.hpp"
#include "support/picture_bytes.hpp"

namespace wardtone {
namespace {

using testing::read_file;
using testing::run_wardtone;
using testing::TemporaryDirectory;
using testing::write_file;

std::size_t occurrences(const std::string& text, const std::string& what) {
  std::size_t count = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++count;
  return count;
}

TEST(CliSequencePage, OnePageShowsTheWholeSequence) {
  TemporaryDirectory in, out;
  // 60 frames, a step down at frame 20: more frames than the filmstrip holds.
  for (int k = 0; k < 60; ++k)
    write_file(in / fmt::format("p_{:03d}.hdr", k), testing::grey_radiance(40, 30, 200, k < 20 ? 136 : 126));
  const auto page_path = out / "sequence.html";
  const auto result = run_wardtone({"--sequence", (in / "p_%03d.hdr").string(), "-o", (out / "p_%03d.png").string(),
                                    "--fps", "20", "--html", page_path.string(), "--report",
                                    (out / "frames.json").string()});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const std::string page = read_file(page_path);
  const auto reports = nlohmann::json::parse(read_file(out / "frames.json"));
  EXPECT_NE(page.find("60 frames at 20 frames a second, temporal adaptation: pattanaik"), std::string::npos);
  EXPECT_EQ(occurrences(page, "<img src=\"data:image/png;base64,"), 48u);
  EXPECT_EQ(occurrences(page, "<tr><td>"), 60u);
  for (int k : {0, 20, 21, 59}) {
    const auto& report = reports.at(static_cast<std::size_t>(k));
    const std::string row = fmt::format("<tr><td>{}</td><td>{:.3f}</td>", k, k / 20.0);
    const std::size_t at = page.find(row);
    ASSERT_NE(at, std::string::npos) << row;
    const std::string adapted = fmt::format("<td>{:.5g}</td><td>{:.5g}</td><td>{:.5g}</td>",
                                            report.at("Lwa").get<double>(), report.at("m").get<double>(),
                                            report.at("n").get<double>());
    EXPECT_NE(page.substr(at, page.find("</tr>", at) - at).find(adapted), std::string::npos) << k;
  }
  EXPECT_EQ(occurrences(page, "<polyline class=\"adapted\""), 1u);
  // Nothing is fetched: the page works from a file, offline.
  EXPECT_NE(page.find("default-src 'none'"), std::string::npos);
}

TEST(CliSequencePage, TheStepsHaveNoPage) {
  TemporaryDirectory in, out;
  write_file(in / "p_1.hdr", testing::grey_radiance(8, 6, 200, 130));
  const auto result = run_wardtone({"stats", (in / "p_1.hdr").string(), "-o", (out / "s.jsonl").string(), "--html",
                                    (out / "page.html").string()});
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(result.err.find("the sequence's page takes the whole --sequence run"), std::string::npos) << result.err;
}

}  // namespace
}  // namespace wardtone
