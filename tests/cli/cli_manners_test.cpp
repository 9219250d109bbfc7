// SPDX-License-Identifier: MIT
// The command line's manners: folders it makes and reads, options it
// suggests, and what it will not write to a terminal.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdint>
#include <cstdio>
#include <span>
#include <filesystem>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <string>
#include <tuple>
#include <vector>

#include "support/command.hpp"
#include "support/exr_fixture.hpp"
#include "support/page_images.hpp"
#include "support/png_decode.hpp"
#include "support/shared_data.hpp"
#include "support/picture_bytes.hpp"

namespace wardtone {
namespace {

namespace fs = std::filesystem;
using testing::read_file;
using testing::run_wardtone;
using testing::TemporaryDirectory;
using testing::write_file;

std::string grey(int width, int height) { return testing::grey_radiance(width, height, 128, 129); }

using Rgb = std::array<std::uint16_t, 3>;
constexpr Rgb no_data_grey{128, 128, 128};

Rgb colour_at(const test::DecodedPng& png, std::uint32_t x, std::uint32_t y) {
  return {png.sample(x, y, 0), png.sample(x, y, 1), png.sample(x, y, 2)};
}

using Points = std::initializer_list<std::pair<std::uint32_t, std::uint32_t>>;

// The pixels at `no_data` are the no-data grey, those at `with_data` not.
void expect_no_data_exactly_at(const test::DecodedPng& png, Points no_data, Points with_data) {
  for (auto [x, y] : no_data) EXPECT_EQ(colour_at(png, x, y), no_data_grey) << x << "," << y;
  for (auto [x, y] : with_data) EXPECT_NE(colour_at(png, x, y), no_data_grey) << x << "," << y;
}

// The colour of a bottom legend's last swatch, the no-data one where the
// legend names no data, at the band's right end (its design: 6 px margin,
// swatch rows 5..25).
Rgb last_swatch(const test::DecodedPng& png, std::uint32_t picture_height) {
  return colour_at(png, png.width - 6u - 10u, picture_height + (5u + 25u) / 2u);
}

TEST(CommandLineManners, AMissingOutputFolderIsCreatedAndSaidSo) {
  TemporaryDirectory directory;
  write_file(directory / "a.hdr", grey(4, 3));
  const fs::path out = directory / "new" / "deeper";
  auto result = run_wardtone({(directory / "a.hdr").string(), "-O", out.string()});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_TRUE(fs::is_regular_file(out / "a.png"));
  EXPECT_NE(result.err.find("wardtone: created the folder " + (directory / "new").string() + "\n"), std::string::npos)
      << result.err;
  EXPECT_NE(result.err.find("wardtone: created the folder " + out.string() + "\n"), std::string::npos) << result.err;
  // Quiet: made all the same, nothing said; an existing folder is not announced.
  const fs::path quiet = directory / "quiet";
  auto silent = run_wardtone({(directory / "a.hdr").string(), "-O", quiet.string(), "-q"});
  ASSERT_EQ(silent.exit_code, 0) << silent.err;
  EXPECT_EQ(silent.err, "");
  EXPECT_TRUE(fs::is_regular_file(quiet / "a.png"));
  auto again = run_wardtone({(directory / "a.hdr").string(), "-O", out.string()});
  EXPECT_EQ(again.err.find("created"), std::string::npos) << again.err;
  // A file where the folder should be is an error, and nothing is made.
  write_file(directory / "plain", "x");
  auto file = run_wardtone({(directory / "a.hdr").string(), "-O", (directory / "plain" / "sub").string()});
  EXPECT_NE(file.exit_code, 0);
  EXPECT_EQ(file.err.rfind("wardtone: error: ", 0), 0u) << file.err;
}

TEST(CommandLineManners, FoldersNeedRecursiveAndGiveTheirPicturesInSortedOrder) {
  TemporaryDirectory in, out;
  fs::create_directories(in / "tree" / "b");
  fs::create_directories(in / "tree" / "a");
  write_file(in / "tree" / "z.hdr", grey(2, 2));
  write_file(in / "tree" / "b" / "c.HDR", grey(3, 2));
  write_file(in / "tree" / "a" / "d.hdr", grey(4, 2));
  write_file(in / "tree" / "notes.txt", "not a picture");
  const std::string tree = (in / "tree").string();

  auto refused = run_wardtone({tree, "-O", out.path().string()});
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_EQ(refused.err, "wardtone: error: " + tree + ": is a folder; -r converts the pictures in it and its subfolders\n");
  EXPECT_EQ(out.entries(), std::vector<std::string>{});

  auto result = run_wardtone({tree, "-r", "-O", out.path().string(), "--report", (out / "all.json").string()});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  auto reports = nlohmann::json::parse(read_file(out / "all.json"));
  ASSERT_EQ(reports.size(), 3u);
  // Sorted by path; the folders inside become folders of the outputs.
  EXPECT_EQ(reports[0]["input"], (in / "tree" / "a" / "d.hdr").string());
  EXPECT_EQ(reports[1]["input"], (in / "tree" / "b" / "c.HDR").string());
  EXPECT_EQ(reports[2]["input"], (in / "tree" / "z.hdr").string());
  EXPECT_EQ(reports[0]["width"], 4);
  EXPECT_EQ(reports[1]["width"], 3);
  EXPECT_TRUE(fs::is_regular_file(out / "a" / "d.png"));
  EXPECT_TRUE(fs::is_regular_file(out / "b" / "c.png"));
  EXPECT_TRUE(fs::is_regular_file(out / "z.png"));

  fs::create_directories(in / "empty");
  auto empty = run_wardtone({(in / "empty").string(), "-r", "-O", out.path().string()});
  EXPECT_EQ(empty.exit_code, 2);
  EXPECT_NE(empty.err.find("holds no picture"), std::string::npos) << empty.err;
  auto single = run_wardtone({tree, "-r", "-o", (out / "x.png").string()});
  EXPECT_EQ(single.exit_code, 2);
}

TEST(CommandLineManners, AnUnknownOptionSuggestsTheClosestKnownOne) {
  auto typo = run_wardtone({"x.hdr", "-o", "x.png", "--ldmx", "250"});
  EXPECT_EQ(typo.exit_code, 2);
  EXPECT_EQ(typo.err, "wardtone: error: unknown option --ldmx; did you mean --ldmax? (see wardtone --help)\n");
  // Swapped letters, a value glued on, a missing INPUT: still the typo is named.
  EXPECT_NE(run_wardtone({"x.hdr", "-o", "x.png", "--contuors", "3"}).err.find("did you mean --contours?"),
            std::string::npos);
  EXPECT_NE(run_wardtone({"x.hdr", "-o", "x.png", "--exclude-abve=5"}).err.find("did you mean --exclude-above?"),
            std::string::npos);
  EXPECT_NE(run_wardtone({"--falsecolr", "f.png"}).err.find("did you mean --falsecolor?"), std::string::npos);
  // Nothing close: no guess.
  auto far = run_wardtone({"x.hdr", "-o", "x.png", "--colour-blind"});
  EXPECT_EQ(far.exit_code, 2);
  EXPECT_EQ(far.err, "wardtone: error: unknown option --colour-blind (see wardtone --help)\n");
  // wardtone info has its own options, and suggests among them.
  auto info = run_wardtone({"info", "--jsn", "x.hdr"});
  EXPECT_EQ(info.exit_code, 2);
  EXPECT_EQ(info.err, "wardtone: error: unknown option --jsn; did you mean --json? (see wardtone info --help)\n");
  EXPECT_EQ(run_wardtone({"info", "--crp", "0,0,1,1"}).err,
            "wardtone: error: unknown option --crp; did you mean --crop? (see wardtone info --help)\n");
  EXPECT_EQ(run_wardtone({"info", "--ldmax", "100", "x.hdr"}).err,
            "wardtone: error: unknown option --ldmax (see wardtone info --help)\n");
}

// Runs `command` under script(1), which gives it a terminal for standard
// output; returns its exit status and what the terminal showed.
std::pair<int, std::string> on_a_terminal(const std::string& command) {
  const std::string line = "script -qec '" + command + "' /dev/null";
  FILE* pipe = ::popen(line.c_str(), "r");
  if (pipe == nullptr) return {-1, ""};
  std::string shown;
  char buffer[4096];
  for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;) shown.append(buffer, n);
  const int status = ::pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, shown};
}

TEST(CommandLineManners, BinaryOutputIsRefusedOnATerminalUnlessForced) {
  if (std::system("command -v script >/dev/null 2>&1") != 0) GTEST_SKIP() << "no script(1) (Debian: bsdutils)";
  TemporaryDirectory directory;
  write_file(directory / "a.hdr", grey(4, 3));
  const std::string program = WARDTONE_EXECUTABLE;
  const std::string input = (directory / "a.hdr").string();

  const auto [refused, shown] = on_a_terminal(program + " " + input + " -o -");
  EXPECT_EQ(refused, 2);
  EXPECT_NE(shown.find("wardtone: error: -o -: standard output is a terminal"), std::string::npos) << shown;
  EXPECT_EQ(shown.find("PNG"), std::string::npos);
  const auto [falsecolor, shown_falsecolor] =
      on_a_terminal(program + " " + input + " -o " + (directory / "a.png").string() + " --falsecolor -");
  EXPECT_EQ(falsecolor, 2);
  EXPECT_NE(shown_falsecolor.find("--falsecolor -: standard output is a terminal"), std::string::npos);
  EXPECT_FALSE(fs::exists(directory / "a.png")) << "no partial output";

  const auto [forced, forced_shown] = on_a_terminal(program + " " + input + " -o - --force");
  EXPECT_EQ(forced, 0) << forced_shown;
  EXPECT_NE(forced_shown.find("PNG"), std::string::npos);
  // A report is text: it may go to the terminal.
  const auto [report, report_shown] =
      on_a_terminal(program + " " + input + " -o " + (directory / "b.png").string() + " --report -");
  EXPECT_EQ(report, 0) << report_shown;
  EXPECT_NE(report_shown.find("\"Lwa\""), std::string::npos);
}

TEST(CommandLineManners, ThePageShowsTheDisplayImageAtItsRealSize) {
  // 700 x 20: well past the 320-pixel thumbnails; the page's display image
  // is the display image itself, pixel for pixel, whatever -o's format.
  TemporaryDirectory directory;
  write_file(directory / "wide.hdr", testing::grey_radiance(700, 20, 150, 130));
  auto result = run_wardtone({(directory / "wide.hdr").string(), "-o", (directory / "wide.png").string(), "--html",
                              (directory / "page.html").string()});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const auto images = testing::page_images(read_file(directory / "page.html"));
  ASSERT_FALSE(images.empty());
  EXPECT_EQ(images[0].width, 700);
  EXPECT_EQ(images[0].height, 20);
  const std::string bytes = testing::base64_decode(images[0].data);
  const auto shown = test::decode_png(std::span(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()));
  const auto written = test::decode_png(directory / "wide.png");
  EXPECT_EQ(shown.samples, written.samples);
  // The strip of other adaptation choices keeps its thumbnails.
  bool small = false;
  for (const auto& image : images) small = small || (image.width <= 320 && image.width > 0);
  EXPECT_TRUE(small);
}

TEST(CommandLineFalseColour, OptionsReachThePicture) {
  TemporaryDirectory directory;
  write_file(directory / "a.hdr", grey(40, 30));  // 179 * 128.5/128 * 2 = 359.4 cd/m²
  const std::string input = (directory / "a.hdr").string(), out = (directory / "a.png").string();
  const auto description = [&](const std::vector<std::string>& extra) {
    std::vector<std::string> arguments{input, "-o", out, "--falsecolor", (directory / "f.png").string()};
    arguments.insert(arguments.end(), extra.begin(), extra.end());
    auto result = run_wardtone(arguments);
    EXPECT_EQ(result.exit_code, 0) << result.err;
    auto png = test::decode_png(directory / "f.png");
    return std::make_tuple(png.width, png.height, png.text_value("Description").value_or(""));
  };
  // falsecolor -s 1000 -n 10.
  auto [w, h, text] = description({"--fc-scale", "linear", "--range", "0,1000", "--steps", "10"});
  EXPECT_NE(text.find("from 0 to 1000 cd/m\xc2\xb2 on a linear scale"), std::string::npos) << text;
  EXPECT_EQ(w, 40u);
  EXPECT_EQ(h, 30u + 48u);
  std::tie(w, h, text) = description({"--legend", "none"});
  EXPECT_EQ(h, 30u);
  std::tie(w, h, text) = description({"--legend-height", "60"});
  EXPECT_EQ(h, 90u);
  std::tie(w, h, text) = description({"--legend", "right", "--legend-width", "80"});
  EXPECT_EQ(w, 120u);
  EXPECT_EQ(h, 30u);
  EXPECT_NE(text.find("legend in the right 80 columns"), std::string::npos) << text;

  // Mistakes are usage errors that name the option.
  for (const auto& bad : std::vector<std::vector<std::string>>{{"--range", "0,1000"},
                                                               {"--fc-scale", "cubic"},
                                                               {"--steps", "0"},
                                                               {"--legend", "left"},
                                                               {"--legend-width", "80"},
                                                               {"--legend", "right", "--legend-height", "80"}}) {
    std::vector<std::string> arguments{input, "-o", out, "--falsecolor", (directory / "g.png").string()};
    arguments.insert(arguments.end(), bad.begin(), bad.end());
    auto result = run_wardtone(arguments);
    EXPECT_EQ(result.exit_code, 2) << bad.front();
    EXPECT_NE(result.err.find(bad.size() == 2 ? bad.front() : bad[2]), std::string::npos) << result.err;
    EXPECT_FALSE(fs::exists(directory / "g.png"));
  }
}

TEST(CommandLineFalseColour, ARelativePictureIsLabelledRelative) {
  // PFM carries no units: the legend says "relative" (unless --scale says
  // the values are cd/m²).
  TemporaryDirectory directory;
  std::string pfm = "Pf\n4 2\n-1.0\n";
  for (int i = 0; i < 8; ++i) {
    const float value = 0.5f + static_cast<float>(i);
    pfm.append(reinterpret_cast<const char*>(&value), sizeof value);
  }
  write_file(directory / "r.pfm", pfm);
  auto result = run_wardtone({(directory / "r.pfm").string(), "-o", (directory / "r.png").string(), "--falsecolor",
                              (directory / "f.png").string(), "-q"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_NE(test::decode_png(directory / "f.png").text_value("Description").value_or("").find("10 relative"),
            std::string::npos);
  result = run_wardtone({(directory / "r.pfm").string(), "-o", (directory / "r.png").string(), "--falsecolor",
                         (directory / "f.png").string(), "--scale", "2"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_NE(test::decode_png(directory / "f.png").text_value("Description").value_or("").find("cd/m\xc2\xb2"),
            std::string::npos);
}

TEST(CommandLineFalseColour, ADeclaredFisheyeViewMasksLitCornersInBothMaps) {
  // Light everywhere and no VIEW line: only --view says that the corners
  // lie outside the image circle (the ellipse inscribed in 300 x 200).
  TemporaryDirectory directory;
  write_file(directory / "a.hdr", grey(300, 200));
  const std::string input = (directory / "a.hdr").string(), out = (directory / "a.png").string();
  // The map that `option` writes, with or without the declared view.
  auto draw = [&](const std::string& option, bool declared) {
    std::vector<std::string> arguments{input, "-o", out, option, (directory / "map.png").string(), "-q"};
    if (declared) arguments.insert(arguments.end(), {"--view", "-vta -vh 180 -vv 180"});
    auto result = run_wardtone(arguments);
    EXPECT_EQ(result.exit_code, 0) << result.err;
    return test::decode_png(directory / "map.png");
  };
  const auto& colour = colour_at;
  const Rgb grey = no_data_grey;
  const auto plain = draw("--falsecolor", false);
  const auto fisheye = draw("--falsecolor", true);
  ASSERT_EQ(fisheye.width, 300u);
  ASSERT_EQ(fisheye.height, plain.height);
  // Pixel centres outside the ellipse: (0, 0), (299, 199), (40, 10); inside: the centre, (150, 1), (1, 100).
  for (auto [x, y] : {std::pair{0u, 0u}, std::pair{299u, 199u}, std::pair{40u, 10u}}) {
    EXPECT_EQ(colour(fisheye, x, y), grey) << x << "," << y;
    EXPECT_EQ(colour(plain, x, y), colour(plain, 150, 100)) << x << "," << y;
  }
  for (auto [x, y] : {std::pair{150u, 100u}, std::pair{150u, 1u}, std::pair{1u, 100u}})
    EXPECT_EQ(colour(fisheye, x, y), colour(plain, 150, 100)) << x << "," << y;
  EXPECT_NE(colour(plain, 150, 100), grey);
  // The legend names no data only when some pixel carries none: its last
  // swatch, at the band's right end, is grey with --view and absent without.
  EXPECT_EQ(last_swatch(fisheye, 200), grey);
  EXPECT_NE(last_swatch(plain, 200), grey);

  // The visibility map judges the circle alone: outside it is black, not
  // the dimmed picture that means "invisible in both".
  const auto plain_map = draw("--visibility", false);
  const auto fisheye_map = draw("--visibility", true);
  const Rgb black{0, 0, 0};
  // The map carries its colour legend below the picture's 200 rows.
  ASSERT_EQ(fisheye_map.width, 300u);
  EXPECT_GT(fisheye_map.height, 200u + 20u);
  EXPECT_EQ(fisheye_map.height, plain_map.height);
  const auto dimmed = colour(plain_map, 150, 100);
  EXPECT_NE(dimmed, black);
  for (auto [x, y] : {std::pair{0u, 0u}, std::pair{299u, 199u}, std::pair{40u, 10u}}) {
    EXPECT_EQ(colour(fisheye_map, x, y), black) << x << "," << y;
    EXPECT_EQ(colour(plain_map, x, y), dimmed) << x << "," << y;
  }
  for (auto [x, y] : {std::pair{150u, 100u}, std::pair{150u, 1u}, std::pair{1u, 100u}})
    EXPECT_EQ(colour(fisheye_map, x, y), dimmed) << x << "," << y;
}

TEST(CommandLineFalseColour, OutsideAnOpenExrDataWindowIsNoDataAndNamed) {
  // 1 everywhere in the data window (50,10)-(349,89) of a 400 x 100
  // display window: no zero among the statistic's pixels, yet the frame
  // around the window carries no data, and the legend says so.
  testing::ExrPart part;
  part.display = Imath::Box2i(Imath::V2i(0, 0), Imath::V2i(399, 99));
  part.data = Imath::Box2i(Imath::V2i(50, 10), Imath::V2i(349, 89));
  part.value = [](int, int, std::size_t, int) { return 1.0f; };
  TemporaryDirectory directory;
  const std::vector<std::uint8_t> bytes = testing::exr_file({part});
  write_file(directory / "w.exr", std::string(bytes.begin(), bytes.end()));
  auto result = run_wardtone({(directory / "w.exr").string(), "-o", (directory / "w.png").string(), "--falsecolor",
                              (directory / "f.png").string(), "--scale", "100"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const auto png = test::decode_png(directory / "f.png");
  ASSERT_EQ(png.width, 400u);
  ASSERT_EQ(png.height, 100u + 48u);
  expect_no_data_exactly_at(png, {{0, 0}, {49, 50}, {350, 50}, {200, 9}, {200, 90}}, {{50, 10}, {349, 89}, {200, 50}});
  EXPECT_EQ(last_swatch(png, 100), no_data_grey);
}

TEST(CommandLineFalseColour, AFisheyesCornersAreNoData) {
  // The evalglare office: VIEW= -vta -vv 182 -vh 182, 786 x 786, black
  // outside the image circle. Those pixels are drawn no-data grey, the
  // circle's pixels in the palette, and the legend names no data.
  const auto shared = testing::shared_data_dir();
  if (!shared) GTEST_SKIP() << "no shared data folder";
  const fs::path office = *shared / "radiance_absolute" / "evalglare_testimage.hdr";
  if (!fs::exists(office)) GTEST_SKIP() << office << " is missing";
  TemporaryDirectory directory;
  auto result = run_wardtone({office.string(), "-o", (directory / "o.png").string(), "--falsecolor",
                              (directory / "f.png").string(), "--range", "20,50000"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const auto png = test::decode_png(directory / "f.png");
  ASSERT_EQ(png.width, 786u);
  ASSERT_GT(png.height, 786u);
  expect_no_data_exactly_at(png, {{0, 0}, {785, 0}, {0, 785}, {785, 785}, {40, 40}},
                            {{393, 393}, {393, 100}, {150, 393}});
  EXPECT_EQ(last_swatch(png, 786), no_data_grey);
}

}  // namespace
}  // namespace wardtone
