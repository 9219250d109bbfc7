// SPDX-License-Identifier: MIT
#include "command_line.hpp"

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <cstdio>
#include <filesystem>
#include <map>
#include <set>
#include <vector>

#include "messages.hpp"
#include "wardtone/core/display_preset.hpp"
#include "wardtone/core/errors.hpp"
#include "wardtone/option_text.hpp"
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

// Outputs are named after the inputs: DIR/<name without extension>.<format>.
Batch make_batch(const ConvertRequest& prototype, const std::vector<std::string>& inputs, const std::string& directory,
                 int threads, bool quiet) {
  if (!std::filesystem::is_directory(directory))
    throw UsageError("", fmt::format("-O {}: is not a folder; create it first", directory));
  Batch batch;
  batch.quiet = quiet;
  batch.threads = threads;
  batch.report_path = prototype.report_path;
  const std::string extension(output_format_of(prototype).name);
  std::set<std::string> names;
  for (const std::string& input : inputs) {
    if (input == "-") throw UsageError("", "-O DIR converts files; standard input needs -o OUTPUT");
    std::filesystem::path stem = std::filesystem::path(input).stem();
    std::string output = (std::filesystem::path(directory) / stem).string() + "." + extension;
    if (!names.insert(output).second)
      throw UsageError("", fmt::format("-O {}: two inputs would both write {}; rename one", directory, output));
    ConvertRequest job = prototype;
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

  // Every default is the library's: a setting not given is left as it is.
  const ToneMapSettings defaults;
  ConvertRequest job;
  std::string ldmax, lda, adapt, region, exclude_above, scale, encode, clip, display, icc, intent;
  int bits = defaults.encoding.bits;
  std::string report, calibrate, fixation, fovea, fov, output_directory;
  std::string method, visibility, falsecolor, range, html;
  int contours = 0;
  std::vector<std::string> inputs;
  bool quiet = false;
  int threads = 0;
  int picture_threads = 0;
  std::string readable;
  for (const FormatRow* row : format_table())
    if (row->reads()) readable += (readable.empty() ? "" : ", ") + std::string(row->read_description);
  cli.add_option("INPUT", inputs, fmt::format("HDR pictures ({}; told by content); - reads standard input", readable))
      ->required();
  auto* single = cli.add_option("-o,--output", job.output,
                                fmt::format("display image; its extension picks the format ({}); - writes standard "
                                            "output",
                                            output_format_names()));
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
  cli.add_option("--format", job.output_format,
                 fmt::format("output format, whatever the extension: {}", output_format_names()));
  std::string displays;
  for (const DisplayPreset& preset : display_presets())
    displays += fmt::format("{}{}: {}", displays.empty() ? "" : "; ", preset.name, preset.help);
  cli.add_option("--display", display,
                 fmt::format("the display: sets primaries, transfer, Ldmax, Lda and bits, which their options "
                             "overrule; {} (default {})",
                             displays, defaults.encoding.display));
  cli.add_option("--icc", icc,
                 "a measured display's ICC profile: codes through Little CMS, the profile embedded, Ldmax from its "
                 "luminance tag");
  cli.add_option("--intent", intent, "with --icc: relative (default; the picture's white is the display's) or absolute");
  cli.add_option("--ldmax", ldmax, fmt::format("display maximum luminance, cd/m2 (default {})", defaults.ldmax));
  cli.add_option("--lda", lda, "display adaptation luminance, cd/m2 (default Ldmax/2)");
  cli.add_option("--adapt", adapt,
                 fmt::format("world adaptation: mean, logmean, median, or a luminance in cd/m2 (default {})",
                             to_string(defaults.adaptation.kind)));
  cli.add_option("--region", region, "adapt to the area x,y,w,h (pixels, origin top-left)");
  cli.add_option("--fixation", fixation,
                 "adapt to the fovea around x,y (pixels from the top-left; several points: x,y;x,y)");
  cli.add_option("--fovea", fovea,
                 fmt::format("the fovea's angular diameter in degrees (default {})", defaults.gaze.fovea_degrees));
  cli.add_option("--fov", fov, "field of view H[,V] in degrees, for pictures without a Radiance VIEW line");
  cli.add_option("--exclude-above", exclude_above, "leave pixels at or above L cd/m2 out of the statistics");
  cli.add_option("--scale", scale, "multiply file values by K to reach cd/m2 (default 1)");
  cli.add_option("--calibrate", calibrate, "set the scale so that the mean luminance of x,y,w,h is L cd/m2");
  cli.add_option("--part", job.reader.exr_part,
                 "OpenEXR multi-part files: the part's name or index (default: the first with colour)");
  cli.add_option("--max-pixels", job.reader.max_pixels, "refuse pictures with more pixels (default 2^36)")
      ->check(CLI::PositiveNumber);
  // Each format's own options, from its row.
  std::map<std::string, int> format_values;
  std::map<std::string, CLI::Option*> format_flags;
  for (const FormatRow* row : format_table()) {
    for (const FormatOption& option : row->options) {
      const std::string name(option.name);
      format_values[name] = option.default_value;
      format_flags[name] = cli.add_option("--" + name, format_values[name],
                                          fmt::format("{} (default {})", option.help, option.default_value))
                               ->check(CLI::Range(option.min, option.max));
    }
  }
  cli.add_option("--encode", encode,
                 fmt::format("transfer function: srgb, gamma=G, linear, pq, hlg (default {})",
                             defaults.encoding.transfer.name()));
  auto* bits_flag = cli.add_option("--bits", bits,
                                   fmt::format("bits per sample: 8 or 16; 10 or 12 for AVIF (default {})",
                                               defaults.encoding.bits))
                        ->check(CLI::IsMember({8, 10, 12, 16}));
  cli.add_option("--clip", clip, "clipping: channel (default) or hue")->check(CLI::IsMember({"channel", "hue"}));
  std::string methods;
  for (const ToneOperator* tone_operator : tone_operators())
    methods += fmt::format("{}{}: {}", methods.empty() ? "" : "; ", tone_operator->name(), tone_operator->help());
  cli.add_option("--method", method, methods);
  cli.add_option("--visibility", visibility, "write a map of where the display keeps or loses visible contrast (PNG)");
  cli.add_option("--falsecolor", falsecolor, "write the luminance in false colour with a legend in cd/m2 (PNG)");
  cli.add_option("--range", range, "false-colour range MIN,MAX in cd/m2 (default: from the picture)");
  cli.add_option("--contours", contours, "false colour: draw N iso-luminance lines")->check(CLI::Range(0, max_contours));
  cli.add_option("--html", html, "write a self-contained HTML report page");
  cli.add_option("--report", report, "write a JSON report to FILE, or - for standard output");

  try {
    cli.parse(argc, argv);
  } catch (const CLI::Success& success) {  // --help and --version
    return {std::nullopt, std::nullopt, false, cli.exit(success)};
  } catch (const CLI::ParseError& error) {
    print_error("", std::string(error.what()) + " (see wardtone --help)");
    return {std::nullopt, std::nullopt, false, 2};
  }

  try {
    if (job.output.empty() && output_directory.empty())
      throw UsageError("", "give -o OUTPUT for one picture or -O DIR for several");
    if (inputs.size() > 1 && output_directory.empty())
      throw UsageError("", "several inputs need -O DIR (one output each), not -o");
    job.input = inputs.front();
    if (!quiet) job.on_warning = print_warning;
    if (!output_directory.empty()) {
      job.output = output_directory + "/batch.png";  // named per file below
      if (job.output_format.empty()) job.output_format = "png";
    }
    ToneMapSettings& settings = job.settings;
    if (!display.empty()) option_text::display(display, settings);
    if (!intent.empty() && icc.empty()) throw UsageError("--intent", "applies to --icc only");
    if (!icc.empty()) {
      if (!display.empty()) throw UsageError("", "--display and --icc both name the display; give one");
      option_text::icc(icc, intent.empty() ? "relative" : intent, settings);
    }
    if (!ldmax.empty()) settings.ldmax = option_text::positive(ldmax, "--ldmax");
    if (!lda.empty()) settings.lda = option_text::positive(lda, "--lda");
    if (!adapt.empty()) option_text::adaptation(adapt, settings.adaptation);
    if (!region.empty()) settings.adaptation.region = option_text::region(region, "--region");
    if (!fixation.empty()) {
      if (!region.empty())
        throw UsageError("", "--region and --fixation both choose the adaptation area; give one");
      settings.gaze.fixations = option_text::fixations(fixation);
    }
    if (!fovea.empty()) settings.gaze.fovea_degrees = option_text::positive(fovea, "--fovea");
    if (!fov.empty()) settings.gaze.field_of_view = option_text::field_of_view(fov);
    if (!exclude_above.empty())
      settings.adaptation.exclude_above = option_text::positive(exclude_above, "--exclude-above");
    if (!scale.empty()) settings.scale = option_text::positive(scale, "--scale");
    if (!calibrate.empty()) {
      if (settings.scale)
        throw UsageError("", "--scale and --calibrate both set the scale; give one of them");
      settings.calibration = option_text::calibration(calibrate);
    }
    if (!encode.empty()) settings.encoding.transfer = option_text::transfer(encode);
    if (bits_flag->count() > 0) settings.encoding.bits = bits;
    if (!clip.empty()) settings.encoding.clip = option_text::clip(clip);
    for (const auto& [name, flag] : format_flags)
      if (flag->count() > 0) job.format_options[name] = format_values[name];
    if (!method.empty()) {
      if (find_tone_operator(method) == nullptr)
        throw UsageError("", fmt::format("--method: expected {}, not '{}'", tone_operator_names(), method));
      settings.method = method;
    }
    if (!report.empty()) job.report_path = report;
    if (!visibility.empty()) job.visibility_path = visibility;
    if (!falsecolor.empty()) job.falsecolor_path = falsecolor;
    if (!html.empty()) job.html_path = html;
    if (!range.empty()) job.falsecolor.range = option_text::luminance_range(range);
    job.falsecolor.contours = contours;
    if ((job.visibility_path || job.falsecolor_path || job.html_path) && !output_directory.empty())
      throw UsageError("", "--visibility, --falsecolor and --html name one file each; convert one picture with -o");
    if (!output_directory.empty()) {
      Batch batch = make_batch(job, inputs, output_directory, threads, quiet);
      check_batch(batch.jobs, batch.report_path);
      return {std::nullopt, std::move(batch), quiet, 0, picture_threads};
    }
    check_request(job);
  } catch (const UsageError& error) {
    print_error(error.subject(), error.message());
    return {std::nullopt, std::nullopt, quiet, 2};
  } catch (const Error& error) {  // an --icc profile that cannot be read
    print_error(error.subject(), error.message());
    return {std::nullopt, std::nullopt, quiet, 1};
  }
  return {std::move(job), std::nullopt, quiet, 0, picture_threads};
}

}  // namespace wardtone::app
