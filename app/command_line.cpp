// SPDX-License-Identifier: MIT
#include "command_line.hpp"

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>
#include <vector>

#include "wardtone/version.hpp"

namespace wardtone::app {
namespace {

constexpr const char* examples = R"(Examples:
  wardtone office.hdr -o office.png
      Ward's scale factor for a 100 cd/m2 display adapted to 50 cd/m2,
      world adaptation = mean luminance of the picture.
  wardtone office.hdr -o office.png --ldmax 250 --adapt logmean --report -
      a brighter display, log-mean adaptation, the report on standard output.
  wardtone sky.hdr -o sky.png --exclude-above 17900 --region 0,0,640,200
      adapt to the top band of the picture, light sources left out.
  wardtone office.hdr -o desk.png --fixation 410,300 --fovea 2
      what a viewer looking at pixel (410, 300) sees: adapt to a 2 degree fovea.
  wardtone office.hdr -o office.png --html office.html --falsecolor office-fc.png --contours 4
      a report page with the false-colour image, the visibility map and the histogram.
  wardtone render.hdr -o - --encode gamma=2.2 --bits 16 > render.png
      16-bit output with a pure 2.2 gamma on standard output.
  cat photo.hdr | wardtone - -o photo.png --scale 1.25 --clip hue)";

double parse_number(const std::string& text, const std::string& option) {
  double value = 0.0;
  const char* end = text.data() + text.size();
  auto [pointer, error] = std::from_chars(text.data(), end, value);
  if (error != std::errc() || pointer != end || !std::isfinite(value))
    throw UsageError(fmt::format("{}: '{}' is not a number", option, text));
  return value;
}

double parse_positive(const std::string& text, const std::string& option) {
  double value = parse_number(text, option);
  if (!(value > 0.0)) throw UsageError(fmt::format("{}: must be positive, not {}", option, text));
  return value;
}

std::vector<std::string> split(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (;;) {
    std::size_t end = text.find(separator, start);
    parts.push_back(text.substr(start, end - start));
    if (end == std::string::npos) return parts;
    start = end + 1;
  }
}

void parse_adaptation(const std::string& text, AdaptationSettings& adaptation) {
  if (text == "mean") {
    adaptation.kind = AdaptationKind::mean;
  } else if (text == "logmean") {
    adaptation.kind = AdaptationKind::logmean;
  } else if (text == "median") {
    adaptation.kind = AdaptationKind::median;
  } else {
    double value = 0.0;
    try {
      value = parse_number(text, "--adapt");
    } catch (const UsageError&) {
      throw UsageError(fmt::format("--adapt: expected mean, logmean, median or a luminance in cd/m2, not '{}'", text));
    }
    if (value < 0.0) throw UsageError(fmt::format("--adapt: a luminance cannot be negative ({})", text));
    adaptation.kind = AdaptationKind::fixed;
    adaptation.fixed_luminance = value;
  }
}

Region parse_region(const std::string& text, const char* option) {
  auto parts = split(text, ',');
  if (parts.size() != 4) throw UsageError(fmt::format("{}: expected x,y,w,h in pixels, not '{}'", option, text));
  std::array<std::int64_t, 4> numbers{};
  for (std::size_t i = 0; i < 4; ++i) {
    const std::string& part = parts[i];
    auto [pointer, error] = std::from_chars(part.data(), part.data() + part.size(), numbers[i]);
    if (error != std::errc() || pointer != part.data() + part.size() || numbers[i] < 0)
      throw UsageError(fmt::format("{}: expected x,y,w,h as non-negative whole numbers, not '{}'", option, text));
  }
  if (numbers[2] == 0 || numbers[3] == 0) throw UsageError(fmt::format("{}: '{}' is empty", option, text));
  return {numbers[0], numbers[1], numbers[2], numbers[3]};
}

Calibration parse_calibration(const std::string& text) {
  auto equals = text.find('=');
  if (equals == std::string::npos)
    throw UsageError(fmt::format("--calibrate: expected x,y,w,h=L (a region and its luminance in cd/m2), not '{}'", text));
  Calibration calibration;
  calibration.region = parse_region(text.substr(0, equals), "--calibrate");
  calibration.luminance = parse_positive(text.substr(equals + 1), "--calibrate");
  return calibration;
}

std::vector<FixationPoint> parse_fixations(const std::string& text) {
  std::vector<FixationPoint> points;
  for (const std::string& part : split(text, ';')) {
    auto numbers = split(part, ',');
    if (numbers.size() != 2)
      throw UsageError(fmt::format("--fixation: expected x,y[;x,y...] in pixels, not '{}'", text));
    points.push_back({parse_number(numbers[0], "--fixation"), parse_number(numbers[1], "--fixation")});
  }
  return points;
}

std::pair<double, std::optional<double>> parse_field_of_view(const std::string& text) {
  auto parts = split(text, ',');
  if (parts.size() > 2) throw UsageError(fmt::format("--fov: expected H[,V] in degrees, not '{}'", text));
  double horizontal = parse_positive(parts[0], "--fov");
  std::optional<double> vertical;
  if (parts.size() == 2) vertical = parse_positive(parts[1], "--fov");
  if (horizontal >= 180.0 || (vertical && *vertical >= 180.0))
    throw UsageError("--fov: a perspective view spans less than 180 degrees");
  return {horizontal, vertical};
}

TransferFunction parse_encoding(const std::string& text) {
  TransferFunction transfer;
  if (text == "srgb") {
    transfer.kind = TransferFunction::Kind::srgb;
  } else if (text == "linear") {
    transfer.kind = TransferFunction::Kind::linear;
  } else if (text.rfind("gamma=", 0) == 0) {
    transfer.kind = TransferFunction::Kind::gamma;
    transfer.gamma = parse_positive(text.substr(6), "--encode gamma");
  } else {
    throw UsageError(fmt::format("--encode: expected srgb, gamma=G or linear, not '{}'", text));
  }
  return transfer;
}

// Outputs are named after the inputs: DIR/<name without extension>.<format>.
Batch make_batch(const Job& prototype, const std::vector<std::string>& inputs, const std::string& directory,
                 int threads) {
  if (!std::filesystem::is_directory(directory))
    throw UsageError(fmt::format("-O {}: is not a folder; create it first", directory));
  Batch batch;
  batch.quiet = prototype.quiet;
  batch.threads = threads;
  batch.report_path = prototype.report_path;
  std::set<std::string> names;
  for (const std::string& input : inputs) {
    if (input == "-") throw UsageError("-O DIR converts files; standard input needs -o OUTPUT");
    std::filesystem::path stem = std::filesystem::path(input).stem();
    std::string output = (std::filesystem::path(directory) / stem).string() + "." + to_string(prototype.output_format);
    if (!names.insert(output).second)
      throw UsageError(fmt::format("-O {}: two inputs would both write {}; rename one", directory, output));
    Job job = prototype;
    job.input = input;
    job.output = output;
    job.report_path.reset();
    batch.jobs.push_back(std::move(job));
  }
  return batch;
}

}  // namespace

ParsedCommandLine parse_command_line(int argc, char** argv) {
  CLI::App cli{"wardtone: HDR pictures in absolute units (cd/m2) to display images with Ward's contrast-based "
               "scale factor, so that a contrast just visible in the scene is just visible on the display.",
               "wardtone"};
  cli.footer(examples);
  cli.set_version_flag("--version", std::string("wardtone ") + version_string);

  Job job;
  std::string ldmax = "100", lda, adapt = "mean", region, exclude_above, scale = "1", encode = "srgb", clip = "channel";
  int bits = 8;
  std::string report, format, calibrate, part, fixation, fovea = "1", fov, output_directory;
  std::string method = "ward", visibility, falsecolor, range, html;
  int contours = 0;
  std::vector<std::string> inputs;
  bool quiet = false;
  int threads = 0;
  int picture_threads = 0;
  cli.add_option("INPUT", inputs,
                 "HDR pictures (Radiance, OpenEXR, TIFF LogLuv/float, PFM; told by content); - reads standard input")
      ->required();
  auto* single = cli.add_option("-o,--output", job.output,
                                "display image; its extension picks the format (png, jpg, tif, ppm, pgm, exr, hdr); - "
                                "writes standard output");
  auto* many = cli.add_option("-O,--output-dir", output_directory,
                              "convert every INPUT into this folder, named after the input (type from --format, "
                              "default png)");
  single->excludes(many);
  cli.add_flag("-q,--quiet", quiet, "no warnings, progress bar or summary; errors are still printed");
  cli.add_option("--jobs", threads,
                 "with -O: threads for the batch, shared by its files and their rows (default: one per core)")
      ->check(CLI::Range(1, 1024));
  cli.add_option("--threads", picture_threads,
                 "threads in all (default: one per core); the output is the same for any number")
      ->check(CLI::Range(1, 1024));
  cli.add_option("--format", format, "output format, whatever the extension: png jpeg tiff ppm pgm exr hdr");
  cli.add_option("--ldmax", ldmax, "display maximum luminance, cd/m2 (default 100)");
  cli.add_option("--lda", lda, "display adaptation luminance, cd/m2 (default Ldmax/2)");
  cli.add_option("--adapt", adapt, "world adaptation: mean (default), logmean, median, or a luminance in cd/m2");
  cli.add_option("--region", region, "adapt to the area x,y,w,h (pixels, origin top-left)");
  cli.add_option("--fixation", fixation,
                 "adapt to the fovea around x,y (pixels from the top-left; several points: x,y;x,y)");
  cli.add_option("--fovea", fovea, "the fovea's angular diameter in degrees (default 1)");
  cli.add_option("--fov", fov, "field of view H[,V] in degrees, for pictures without a Radiance VIEW line");
  cli.add_option("--exclude-above", exclude_above, "leave pixels at or above L cd/m2 out of the statistics");
  cli.add_option("--scale", scale, "multiply file values by K to reach cd/m2 (default 1)");
  cli.add_option("--calibrate", calibrate, "set the scale so that the mean luminance of x,y,w,h is L cd/m2");
  cli.add_option("--part", part, "OpenEXR multi-part files: the part's name or index (default: the first with colour)");
  cli.add_option("--quality", job.jpeg_quality, "JPEG quality 1..100 (default 92)")->check(CLI::Range(1, 100));
  cli.add_option("--max-pixels", job.reader.max_pixels, "refuse pictures with more pixels (default 2^36)")
      ->check(CLI::PositiveNumber);
  cli.add_option("--png-level", job.png_compression_level, "PNG compression 0..9: 0 stored, 1 ISA-L's fast deflate (default, fastest), 2..9 zlib's levels (smaller, slower)")
      ->check(CLI::Range(0, 9));
  cli.add_option("--encode", encode, "transfer function: srgb (default), gamma=G, linear");
  cli.add_option("--bits", bits, "bits per sample: 8 (default) or 16")->check(CLI::IsMember({8, 16}));
  cli.add_option("--clip", clip, "clipping: channel (default) or hue")->check(CLI::IsMember({"channel", "hue"}));
  cli.add_option("--method", method, "ward (default), mean (n = 1/(2 Lav)) or ferwerda (cones and rods)");
  cli.add_option("--visibility", visibility, "write a map of where the display keeps or loses visible contrast (PNG)");
  cli.add_option("--falsecolor", falsecolor, "write the luminance in false colour with a legend in cd/m2 (PNG)");
  cli.add_option("--range", range, "false-colour range MIN,MAX in cd/m2 (default: from the picture)");
  cli.add_option("--contours", contours, "false colour: draw N iso-luminance lines")->check(CLI::Range(0, 100));
  cli.add_option("--html", html, "write a self-contained HTML report page");
  cli.add_option("--report", report, "write a JSON report to FILE, or - for standard output");

  try {
    cli.parse(argc, argv);
  } catch (const CLI::Success& success) {  // --help and --version
    return {std::nullopt, std::nullopt, false, cli.exit(success)};
  } catch (const CLI::ParseError& error) {
    std::fprintf(stderr, "wardtone: error: %s (see wardtone --help)\n", error.what());
    return {std::nullopt, std::nullopt, false, 2};
  }

  try {
    if (job.output.empty() && output_directory.empty())
      throw UsageError("give -o OUTPUT for one picture or -O DIR for several");
    if (inputs.size() > 1 && output_directory.empty())
      throw UsageError("several inputs need -O DIR (one output each), not -o");
    job.input = inputs.front();
    job.quiet = quiet;
    if (!output_directory.empty()) job.output = output_directory + "/batch.png";  // validated per file below
    ToneMapSettings& settings = job.settings;
    settings.ldmax = parse_positive(ldmax, "--ldmax");
    if (!lda.empty()) settings.lda = parse_positive(lda, "--lda");
    parse_adaptation(adapt, settings.adaptation);
    if (!region.empty()) settings.adaptation.region = parse_region(region, "--region");
    if (!fixation.empty()) {
      if (!region.empty()) throw UsageError("--region and --fixation both choose the adaptation area; give one");
      settings.gaze.fixations = parse_fixations(fixation);
    }
    settings.gaze.fovea_degrees = parse_positive(fovea, "--fovea");
    if (!fov.empty()) settings.gaze.field_of_view = parse_field_of_view(fov);
    if (!exclude_above.empty()) settings.adaptation.exclude_above = parse_positive(exclude_above, "--exclude-above");
    settings.scale = parse_positive(scale, "--scale");
    if (!calibrate.empty()) {
      if (settings.scale != 1.0) throw UsageError("--scale and --calibrate both set the scale; give one of them");
      settings.calibration = parse_calibration(calibrate);
    }
    job.reader.exr_part = part;  // max_pixels is parsed straight into job.reader
    if (!format.empty()) {
      auto chosen = output_format_from_name(format);
      if (!chosen)
        throw UsageError(fmt::format("--format: '{}' is not one of {}", format, supported_output_formats()));
      job.output_format = *chosen;
    } else if (job.output != "-" && output_directory.empty()) {
      auto by_extension = output_format_from_extension(job.output);
      if (!by_extension)
        throw UsageError(fmt::format("{}: cannot tell the output format from the extension; use --format ({})",
                                     job.output, supported_output_formats()));
      job.output_format = *by_extension;
    }
    if (job.output_format == OutputFormat::jpeg && bits != 8)
      throw UsageError("--bits 16: JPEG holds 8 bits per sample; use png or tiff for 16");
    settings.encoding.transfer = parse_encoding(encode);
    settings.encoding.bits = bits;
    settings.encoding.clip = clip == "hue" ? ClipMode::hue : ClipMode::channel;
    // HDR outputs hold linear display values: no transfer function applies.
    if (is_linear_float(job.output_format)) settings.encoding.transfer.kind = TransferFunction::Kind::linear;
    if (!report.empty()) job.report_path = report;
    auto chosen_method = parse_method(method);
    if (!chosen_method) throw UsageError(fmt::format("--method: expected ward, mean or ferwerda, not '{}'", method));
    settings.method = *chosen_method;
    if (!visibility.empty()) job.visibility_path = visibility;
    if (!falsecolor.empty()) job.falsecolor_path = falsecolor;
    if (!html.empty()) job.html_path = html;
    if (!range.empty()) {
      auto bounds = split(range, ',');
      if (bounds.size() != 2) throw UsageError(fmt::format("--range: expected MIN,MAX in cd/m2, not '{}'", range));
      double low = parse_positive(bounds[0], "--range"), high = parse_positive(bounds[1], "--range");
      if (!(low < high)) throw UsageError(fmt::format("--range: MIN must be below MAX, not '{}'", range));
      job.falsecolor.range = std::pair{low, high};
    }
    job.falsecolor.contours = contours;
    if ((job.visibility_path || job.falsecolor_path || job.html_path) && !output_directory.empty())
      throw UsageError("--visibility, --falsecolor and --html name one file each; convert one picture with -o");
    if (job.output == "-" && report == "-")
      throw UsageError("-o - and --report - cannot both use standard output");
    if (job.input != "-" && job.output == job.input)
      throw UsageError(fmt::format("{}: is the input picture; choose another output", job.output));
    if (!output_directory.empty()) return {std::nullopt, make_batch(job, inputs, output_directory, threads), quiet, 0, picture_threads};
  } catch (const UsageError& error) {
    std::fprintf(stderr, "wardtone: error: %s\n", error.what());
    return {std::nullopt, std::nullopt, quiet, 2};
  }
  return {std::move(job), std::nullopt, quiet, 0, picture_threads};
}

}  // namespace wardtone::app
