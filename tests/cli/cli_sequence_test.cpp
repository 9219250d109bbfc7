// SPDX-License-Identifier: MIT
// Sequences through the program: the tunnel's adaptation against values
// worked from the formulas of docs/METHOD.md §8, and the farm split
// (stats, plan, apply as separate processes) against the one-machine run.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "support/command.hpp"
#include "support/external_tool.hpp"
#include "support/picture_bytes.hpp"
#include "support/png_decode.hpp"

namespace wardtone {
namespace {

using testing::read_file;
using testing::run_wardtone;
using testing::TemporaryDirectory;
using testing::write_file;

// 25 fps for 3 s: about 5000 cd/m² outside, 5 inside from frame 25 to 49.
void write_tunnel(const TemporaryDirectory& directory) {
  for (int k = 0; k < 75; ++k) {
    const bool inside = k >= 25 && k < 50;
    // RGBE grey: 179 (m + 0.5) / 256 * 2^(e - 128) cd/m².
    write_file(directory / fmt::format("f_{:04d}.hdr", k),
               testing::grey_radiance(8, 6, inside ? 228 : 223, inside ? 123 : 133));
  }
}

void expect_same_frame(const std::filesystem::path& a, const std::filesystem::path& b) {
  EXPECT_EQ(test::picture_difference(test::decode_png(a), test::decode_png(b)), "") << a << " and " << b;
}

double ward_m(double lwa, double lda) { return std::pow((1.219 + std::pow(lda, 0.4)) / (1.219 + std::pow(lwa, 0.4)), 2.5); }

nlohmann::json frame_report(const nlohmann::json& reports, int k) { return reports.at(static_cast<std::size_t>(k)); }

double factor(const nlohmann::json& report, const std::string& name) {
  for (const auto& entry : report.at("method_factors").items())
    if (entry.key() == name) return entry.value().get<double>();
  ADD_FAILURE() << "no factor " << name << " in " << report.at("method_factors").dump();
  return NAN;
}

TEST(CliSequence, TheTunnelFollowsPattanaiksModelFrameByFrame) {
  TemporaryDirectory in, out;
  write_tunnel(in);
  auto result = run_wardtone({"--sequence", (in / "f_%04d.hdr").string(), "-o", (out / "f_%04d.png").string(),
                              "--fps", "25", "--report", (out / "frames.json").string()});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const auto reports = nlohmann::json::parse(read_file(out / "frames.json"));
  ASSERT_EQ(reports.size(), 75u);
  // Frame 0 is adapted to itself; frame 25 names the target it moves to.
  const double outside = frame_report(reports, 0).at("Lwa").get<double>();
  const double inside = factor(frame_report(reports, 25), "target_lwa");
  EXPECT_NEAR(outside, 5000.8, 0.1);
  EXPECT_NEAR(inside, 4.993, 0.001);
  // Cones: t0 = 0.08 s, tau = 110 s, K = 2.2e8; each frame seen for 0.04 s.
  const double decay = std::exp(-0.04 / 0.080);
  auto steady = [](double g) { return 1.0 / (1.0 + g * 110.0 / 2.2e8); };
  double a = outside, b = steady(outside);
  for (int k = 1; k <= 51; ++k) {
    const double g = k >= 25 && k < 50 ? inside : outside;
    a = g + (a - g) * decay;
    b = steady(g) + (b - steady(g)) * std::exp(-(1.0 / 110.0 + g / 2.2e8) * 0.04);
    if (k == 25 || k == 26 || k == 50 || k == 51) {
      const auto& report = frame_report(reports, k);
      const double m = ward_m(a, 50.0) * b / steady(a);
      EXPECT_NEAR(report.at("Lwa").get<double>(), a, 1e-9 * a) << k;
      EXPECT_NEAR(report.at("m").get<double>(), m, 1e-9 * m) << k;
      EXPECT_NEAR(report.at("n").get<double>(), m / 100.0, 1e-11 * m) << k;
    }
  }
  // Frame 0 is the first frame's steady state: Ward's own factor.
  EXPECT_NEAR(frame_report(reports, 0).at("m").get<double>(), ward_m(outside, 50.0), 1e-12);
}

TEST(CliSequence, TheTunnelWithTheRateModel) {
  TemporaryDirectory in, out;
  write_tunnel(in);
  auto result = run_wardtone({"--sequence", (in / "f_%04d.hdr").string(), "--frames", "0-74", "-o",
                              (out / "f_%04d.png").string(), "--fps", "25", "--temporal", "rate", "--adapt-rate",
                              "3,1", "--report", (out / "frames.json").string()});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const auto reports = nlohmann::json::parse(read_file(out / "frames.json"));
  const double outside = frame_report(reports, 0).at("Lwa").get<double>();
  // Down one stop a second: 0.04 stop a frame, 25 frames in; then up 3.
  const double a25 = outside * std::exp2(-0.04);
  const double a49 = outside * std::exp2(-1.0);
  const double a50 = a49 * std::exp2(0.12);
  for (const auto& [k, a] : {std::pair{25, a25}, std::pair{49, a49}, std::pair{50, a50}}) {
    const auto& report = frame_report(reports, k);
    EXPECT_NEAR(report.at("Lwa").get<double>(), a, 1e-9 * a) << k;
    EXPECT_NEAR(report.at("m").get<double>(), ward_m(a, 50.0), 1e-9 * ward_m(a, 50.0)) << k;
  }
}

TEST(CliSequence, StatsPlanAndApplyInSeparateProcessesGiveTheSameFrames) {
  TemporaryDirectory in, whole, split, work;
  write_tunnel(in);
  for (const std::string threads : {"1", "2"}) {
    SCOPED_TRACE("--threads " + threads);
    ASSERT_EQ(run_wardtone({"--sequence", (in / "f_%04d.hdr").string(), "--frames", "20-55", "-o",
                            (whole / "f_%04d.png").string(), "--fps", "25", "--threads", threads})
                  .exit_code,
              0);
    // Frames dealt out of order to three processes for each step.
    const std::vector<std::vector<int>> deals{{55, 21, 37, 20, 44}, {30, 22, 50, 23, 24, 25, 26, 27, 28, 29},
                                              {31, 32, 33, 34, 35, 36, 38, 39, 40, 41, 42, 43, 45, 46, 47, 48,
                                               49, 51, 52, 53, 54}};
    std::vector<std::string> statistics;
    for (std::size_t d = 0; d < deals.size(); ++d) {
      std::vector<std::string> arguments{"stats", "--threads", threads};
      for (int k : deals[d]) arguments.push_back((in / fmt::format("f_{:04d}.hdr", k)).string());
      statistics.push_back((work / fmt::format("stats{}.jsonl", d)).string());
      arguments.insert(arguments.end(), {"-o", statistics.back()});
      const auto result = run_wardtone(arguments);
      ASSERT_EQ(result.exit_code, 0) << result.err;
    }
    const std::string plan = (work / "plan.json").string();
    ASSERT_EQ(run_wardtone({"plan", statistics[2], statistics[0], statistics[1], "-o", plan, "--fps", "25"}).exit_code,
              0);
    for (std::size_t d = deals.size(); d-- > 0;) {
      std::vector<std::string> arguments{"apply", "--plan", plan, "--threads", threads, "-o",
                                         (split / "f_%04d.png").string()};
      for (int k : deals[d]) arguments.push_back((in / fmt::format("f_{:04d}.hdr", k)).string());
      const auto result = run_wardtone(arguments);
      ASSERT_EQ(result.exit_code, 0) << result.err;
    }
    for (int k = 20; k <= 55; ++k) {
      const std::string name = fmt::format("f_{:04d}.png", k);
      expect_same_frame(whole / name, split / name);
    }
    // The adaptation is not each frame's own: inside frames differ from a
    // run without the temporal model.
    ASSERT_EQ(run_wardtone({"--sequence", (in / "f_%04d.hdr").string(), "--frames", "20-55", "-o",
                            (work / "none_%04d.png").string(), "--temporal", "none"})
                  .exit_code,
              0);
    EXPECT_FALSE(test::decode_png(whole / "f_0026.png").samples == test::decode_png(work / "none_0026.png").samples);
    // Without the model a frame is the picture a run of its own gives.
    ASSERT_EQ(run_wardtone({(in / "f_0026.hdr").string(), "-o", (work / "alone.png").string()}).exit_code, 0);
    expect_same_frame(work / "alone.png", work / "none_0026.png");
  }
}

TEST(CliSequence, AMissingFrameStopsTheRunBeforeAnyOutput) {
  TemporaryDirectory in, out;
  for (int k : {0, 1, 3}) write_file(in / fmt::format("f_{:04d}.hdr", k), testing::grey_radiance(4, 3, 128, 129));
  auto result = run_wardtone({"--sequence", (in / "f_%04d.hdr").string(), "--frames", "0-3", "-o",
                              (out / "f_%04d.png").string()});
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_NE(result.err.find("wardtone: error: " + (in / "f_0002.hdr").string() + ": cannot open"), std::string::npos)
      << result.err;
  EXPECT_TRUE(out.entries().empty());
  // With --keep-going the frame is named and left out; its time stays a gap.
  result = run_wardtone({"--sequence", (in / "f_%04d.hdr").string(), "--frames", "0-3", "-o",
                         (out / "f_%04d.png").string(), "--keep-going", "-q"});
  EXPECT_EQ(result.exit_code, 1) << result.err;
  EXPECT_NE(result.err.find("(frame 2 left out: --keep-going)"), std::string::npos) << result.err;
  EXPECT_EQ(out.entries(), (std::vector<std::string>{"f_0000.png", "f_0001.png", "f_0003.png"}));
}

TEST(CliSequence, AFrameThatFailsLateLeavesNoneOfTheFrames) {
  // Each frame is decoded once, and mapped while later frames are still
  // being read: the first frames' outputs wait, written, for the last one.
  // The last frame reads well, but its output is too big for the file-size
  // limit, so it fails in the mapping, after the others were written.
  TemporaryDirectory in, out;
  for (int k = 0; k < 8; ++k)
    write_file(in / fmt::format("f_{:04d}.hdr", k), testing::grey_radiance(k == 7 ? 512 : 4, k == 7 ? 128 : 3, 128, 129));
  write_file(out / "f_0000.ppm", "an older frame");
  // ulimit -f counts blocks of 512 or 1024 bytes: 64 of them hold the small
  // frames' PPMs (65 bytes) and the report, not the last frame's PPM (196 KB).
  const std::vector<std::string> arguments{"--sequence", (in / "f_%04d.hdr").string(), "--frames", "0-7", "-o",
                                           (out / "f_%04d.ppm").string(), "--report", (out / "frames.json").string()};
  for (const char* threads : {"1", "2"}) {
    SCOPED_TRACE(threads);
    std::vector<std::string> run = arguments;
    run.insert(run.end(), {"--threads", threads});
    const auto result = run_wardtone(run, "", "ulimit -f 64");
    EXPECT_EQ(result.exit_code, 1) << "killed by SIGXFSZ?";
    EXPECT_NE(result.err.find("wardtone: error: " + (out / "f_0007.ppm").string() + ": "), std::string::npos)
        << result.err;
    EXPECT_EQ(out.entries(), std::vector<std::string>{"f_0000.ppm"});
    EXPECT_EQ(read_file(out / "f_0000.ppm"), "an older frame");
  }
  // With --keep-going the others appear, and the report says which failed.
  std::vector<std::string> run = arguments;
  run.insert(run.end(), {"--keep-going", "-q"});
  const auto result = run_wardtone(run, "", "ulimit -f 64");
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_EQ(out.entries().size(), 8u);  // seven frames and the report
  EXPECT_FALSE(std::filesystem::exists(out / "f_0007.ppm"));
  EXPECT_NE(read_file(out / "f_0000.ppm"), "an older frame");
  const auto report = nlohmann::json::parse(read_file(out / "frames.json"));
  ASSERT_EQ(report.size(), 8u);
  EXPECT_FALSE(report[6].contains("error"));
  EXPECT_EQ(report[7].at("input").get<std::string>(), (in / "f_0007.hdr").string());
  EXPECT_TRUE(report[7].contains("error"));
}

TEST(CliSequence, AnUnreadableFrameLeftOutKeepsTheVideoAndThePage) {
  if (!testing::find_tool("ffmpeg")) GTEST_SKIP() << "ffmpeg is not installed";
  TemporaryDirectory in, out;
  for (int k : {0, 1, 3}) write_file(in / fmt::format("f_{:04d}.hdr", k), testing::grey_radiance(16, 8, 128, 129));
  const auto result = run_wardtone({"--sequence", (in / "f_%04d.hdr").string(), "--frames", "0-3", "--video",
                                    (out / "v.mp4").string(), "--html", (out / "p.html").string(), "--keep-going", "-q"});
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_NE(result.err.find("(frame 2 left out: --keep-going)"), std::string::npos) << result.err;
  EXPECT_EQ(out.entries(), (std::vector<std::string>{"p.html", "v.mp4"}));
}

TEST(CliSequence, ApplyReportsAnUnreadableFrameAsFailed) {
  TemporaryDirectory in, work;
  for (int k = 0; k < 3; ++k) write_file(in / fmt::format("f_{:04d}.hdr", k), testing::grey_radiance(4, 3, 128, 129));
  const std::vector<std::string> frames{(in / "f_0000.hdr").string(), (in / "f_0001.hdr").string(),
                                        (in / "f_0002.hdr").string()};
  std::vector<std::string> stats{"stats", "-o", (work / "s.jsonl").string()};
  stats.insert(stats.end(), frames.begin(), frames.end());
  ASSERT_EQ(run_wardtone(stats).exit_code, 0);
  ASSERT_EQ(run_wardtone({"plan", (work / "s.jsonl").string(), "-o", (work / "plan.json").string()}).exit_code, 0);
  write_file(in / "f_0001.hdr", "not a picture any more");
  std::vector<std::string> apply{"apply", "--plan", (work / "plan.json").string(), "-o", (work / "o_%04d.png").string(),
                                 "--report", (work / "r.json").string(), "--keep-going"};
  apply.insert(apply.end(), frames.begin(), frames.end());
  const auto result = run_wardtone(apply);
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_EQ(result.err.find("left out"), std::string::npos) << result.err;
  const auto report = nlohmann::json::parse(read_file(work / "r.json"));
  ASSERT_EQ(report.size(), 3u);
  EXPECT_TRUE(report[1].contains("error"));
  EXPECT_FALSE(report[2].contains("error"));
  EXPECT_TRUE(std::filesystem::exists(work / "o_0002.png"));
  EXPECT_FALSE(std::filesystem::exists(work / "o_0001.png"));
}

TEST(CliSequence, FerwerdasRodsArePlannedToo) {
  TemporaryDirectory in, work;
  for (int k = 0; k < 3; ++k)
    write_file(in / fmt::format("f_{:04d}.hdr", k), testing::grey_radiance(4, 3, 128, k == 0 ? 129 : 120));
  ASSERT_EQ(run_wardtone({"stats", "--method", "ferwerda", (in / "f_0000.hdr").string(), (in / "f_0001.hdr").string(),
                          (in / "f_0002.hdr").string(), "-o", (work / "s.jsonl").string()})
                .exit_code,
            0);
  ASSERT_EQ(run_wardtone({"plan", (work / "s.jsonl").string(), "-o", (work / "plan.json").string()}).exit_code, 0);
  const auto plan = nlohmann::json::parse(read_file(work / "plan.json"));
  ASSERT_EQ(plan.at("frames").size(), 3u);
  EXPECT_TRUE(plan.at("frames")[1].contains("rods"));
  EXPECT_GT(plan.at("frames")[1].at("rods").at("adaptation").get<double>(),
            plan.at("frames")[1].at("target_rods").get<double>());
}

TEST(CliSequence, UsageMistakes) {
  TemporaryDirectory in;
  write_file(in / "f_0000.hdr", testing::grey_radiance(4, 3, 128, 129));
  EXPECT_EQ(run_wardtone({"--sequence", (in / "f_%04d.hdr").string(), "-o", "out.png"}).exit_code, 2);
  EXPECT_EQ(run_wardtone({"--sequence", (in / "f_%04d.hdr").string(), "-o", "o_%d.png", "--temporal", "fast"}).exit_code,
            2);
  EXPECT_EQ(run_wardtone({"--sequence", (in / "f_%d_%d.hdr").string(), "-o", "o_%d.png"}).exit_code, 2);
  EXPECT_EQ(run_wardtone({"apply", (in / "f_0000.hdr").string(), "-o", "o_%d.png"}).exit_code, 2);
}

}  // namespace
}  // namespace wardtone
