// SPDX-License-Identifier: MIT
#include "command_line.hpp"

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <initializer_list>
#include <map>
#include <memory>
#include <optional>
#include <system_error>
#include <utility>
#include <set>
#include <string>
#include <utility>
#include <string_view>
#include <vector>

#include "batch_inputs.hpp"
#include "documentation.hpp"
#include "help_format.hpp"
#include "info_command.hpp"
#include "messages.hpp"
#include "option_suggestion.hpp"
#include "reader_options.hpp"
#include "wardtone/core/display_preset.hpp"
#include "wardtone/core/errors.hpp"
#include "wardtone/core/text.hpp"
#include "wardtone/option_text.hpp"
#include "wardtone/setting_text.hpp"
#include "wardtone/version.hpp"
#include "wardtone/viewer.hpp"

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
  wardtone office.hdr -o office.png --html office.html --falsecolor fc.png
      a report page with the false colour, the visibility map and the histogram.
  wardtone view office.hdr [-o office.html] [--viewer-size 2048|full]
      the interactive viewer page: click to fixate, hover to read cd/m2.
  wardtone render.hdr -o - --encode gamma=2.2 --bits 16 > render.png
      16-bit output with a pure 2.2 gamma on standard output.
  cat photo.hdr | wardtone - -o photo.png --scale 1.25 --clip hue
  wardtone fish.hdr -o fish.png --view "-vta -vh 180 -vv 180"
      a camera fisheye without a VIEW line whose circle fills the frame.
  wardtone info --json render.hdr
      what a picture holds: header, channels and luminance statistics.)";

// Outputs are named after the inputs: DIR/<name without extension>.<format>,
// DIR/<sub>/<name>.<format> for a picture found in a folder's subfolder.
Batch make_batch(const ConvertRequest& prototype, const std::vector<BatchInput>& inputs, const std::string& directory,
                 int threads, bool quiet) {
  if (std::filesystem::exists(directory) && !std::filesystem::is_directory(directory))
    throw UsageError("", fmt::format("-O {}: is not a folder", directory));
  Batch batch;
  batch.quiet = quiet;
  batch.threads = threads;
  batch.report_path = prototype.report_path;
  const std::string extension(output_format_of(prototype).name);
  std::set<std::string> names;
  for (const BatchInput& input : inputs) {
    if (input.path == "-") throw UsageError("", "-O DIR converts files; standard input needs -o OUTPUT");
    std::string output = (std::filesystem::path(directory) / input.name).string() + "." + extension;
    if (!names.insert(output).second)
      throw UsageError("", fmt::format("-O {}: two inputs would both write {}; rename one", directory, output));
    ConvertRequest job = prototype;
    job.input = input.path;
    job.output = output;
    job.report_path.reset();
    batch.jobs.push_back(std::move(job));
  }
  return batch;
}

// -O DIR and the subfolders the outputs need, made as `mkdir -p` would;
// each folder made is named on standard error unless quiet.
void make_output_folders(const Batch& batch, const std::string& directory, bool quiet) {
  std::set<std::filesystem::path> folders{directory};
  for (const ConvertRequest& job : batch.jobs) folders.insert(std::filesystem::path(job.output).parent_path());
  for (const std::filesystem::path& folder : folders) {
    std::vector<std::filesystem::path> missing;
    for (std::filesystem::path at = folder; !at.empty() && !std::filesystem::exists(at); at = at.parent_path()) {
      missing.push_back(at);
      if (at == at.parent_path()) break;
    }
    std::error_code error;
    std::filesystem::create_directories(folder, error);
    if (error) throw UsageError("", fmt::format("-O {}: cannot create the folder {}: {}", directory, folder.string(),
                                                error.message()));
    if (!quiet)
      for (auto it = missing.rbegin(); it != missing.rend(); ++it)
        std::fputs(fmt::format("wardtone: created the folder {}\n", terminal_text(it->string())).c_str(), stderr);
  }
}

// Binary pictures on standard output are refused while it is a terminal, as
// gzip refuses: they would only garble it.
void refuse_binary_on_terminal(const ConvertRequest& job, bool force) {
  if (force || ::isatty(STDOUT_FILENO) == 0) return;
  for (const auto& [option, path] : {std::pair<const char*, std::optional<std::string>>{"-o", job.output},
                                     {"--visibility", job.visibility_path},
                                     {"--falsecolor", job.falsecolor_path}})
    if (path && *path == "-")
      throw UsageError("", fmt::format("{} -: standard output is a terminal; redirect it to a file or a pipe, or "
                                       "give --force to write the picture there all the same",
                                       option));
}

}  // namespace

ParsedCommandLine parse_command_line(int argc, char** argv) {
  // `wardtone view IN [-o PAGE]`: the same options, and the viewer page alone.
  const bool view_mode = argc > 1 && std::string_view(argv[1]) == "view";
  // wardtone stats|plan|apply: a sequence's steps, taking a run's options.
  std::optional<SequenceStep> step;
  std::vector<char*> arguments(argv, argv + argc);
  if (argc > 1) {
    const std::string first = argv[1];
    if (first == "stats") step = SequenceStep::stats;
    if (first == "plan") step = SequenceStep::plan;
    if (first == "apply") step = SequenceStep::apply;
  }
  if (step || view_mode) arguments.erase(arguments.begin() + 1);
  bool sequence_given = step.has_value();
  for (char* argument : arguments) sequence_given |= std::string(argument).rfind("--sequence", 0) == 0;
  CLI::App cli{"wardtone: HDR pictures in absolute units (cd/m2) to display images with Ward's contrast-based "
               "scale factor, so that a contrast just visible in the scene is just visible on the display.",
               "wardtone"};
  cli.footer(examples);
  cli.formatter(std::make_shared<HelpFormatter>());
  cli.set_version_flag("--version", std::string("wardtone ") + version_string);

  // Every default is the library's: a setting not given is left as it is.
  const ToneMapSettings defaults;
  ConvertRequest job;
  std::string ldmax, lda, adapt, region, exclude_above, scale, encode, clip, display, icc, intent;
  int bits = defaults.encoding.bits;
  std::string report, calibrate, fixation, fovea, fov, output_directory;
  std::string method, visibility, falsecolor, range, html;
  int contours = 0;
  std::optional<int> steps;
  std::optional<std::int64_t> legend_width, legend_height;
  std::string fc_scale, legend;
  std::vector<std::string> inputs;
  bool quiet = false;
  int threads = 0;
  int picture_threads = 0;
  std::string readable;
  for (const FormatRow* row : format_table())
    if (row->reads()) readable += (readable.empty() ? "" : ", ") + std::string(row->read_description);
  auto* input_option = cli.add_option(
      "INPUT", inputs, fmt::format("HDR pictures ({}; told by content); - reads standard input", readable));
  if (!sequence_given) input_option->required();
  SequenceOptions sequence;
  cli.add_option("--sequence", sequence.pattern,
                 "frames with the eye's adaptation over time: a pattern (shot/frame_%04d.exr) or the first of an "
                 "ordered list; -o is the output pattern (out/frame_%04d.png)");
  cli.add_option("--frames", sequence.frames, "with a --sequence pattern: the frames A-B[:STEP] (default: those on disk)");
  cli.add_option("--fps", sequence.fps, fmt::format("frames a second (default: the EXR framesPerSecond, else {})", TemporalSettings{}.fps));
  cli.add_option("--temporal", sequence.temporal, "adaptation over time: none, pattanaik (default) or rate");
  cli.add_option("--adapt-rate", sequence.adapt_rate,
                 fmt::format("with --temporal rate: UP,DOWN stops a second (default {},{})", TemporalSettings{}.rate_up,
                             TemporalSettings{}.rate_down));
  cli.add_option("--initial-adaptation", sequence.initial_adaptation,
                 "the viewer's adaptation before the first frame, cd/m2 (default: adapted to it)");
  cli.add_option("--video", sequence.video,
                 "with --sequence: the frames as a video too (.mp4, .mov, .mkv; H.264, or 10-bit HEVC for PQ, HLG "
                 "and deeper displays), made by ffmpeg");
  cli.add_option("--fixation-file", sequence.fixation_file,
                 "a gaze track: lines FRAME X Y (pixels); each frame adapts to its points, a frame without lines "
                 "to the latest before it");
  cli.add_flag("--keep-going", sequence.keep_going, "leave out frames that cannot be read, naming them");
  cli.add_option("--plan", sequence.plan, "wardtone apply: the plan that wardtone plan wrote");
  auto* single = cli.add_option("-o,--output", job.output,
                                fmt::format("display image; its extension picks the format ({}); - writes standard "
                                            "output",
                                            output_format_names()));
  auto* many = cli.add_option("-O,--output-dir", output_directory,
                              "convert every INPUT into this folder, named after the input (type from --format, "
                              "default png)");
  single->excludes(many);
  cli.add_flag("-q,--quiet", quiet, "no warnings, progress bar or summary; errors are still printed");
  bool recursive = false, force = false;
  cli.add_flag("-r,--recursive", recursive,
               "with -O: an INPUT folder gives every picture in it and its subfolders, in sorted order");
  cli.add_flag("--force", force, "write a picture to standard output even when it is a terminal");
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
  // Which part, what the file does not say (or says wrongly), and reduction before mapping.
  ReaderOptionText reader_text;
  add_reader_options(cli, job.reader, reader_text);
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
  cli.add_option("--clip", clip,
                 "clipping: channel (the default; the histogram curve's is desaturate), hue, or desaturate "
                 "(toward the pixel's own luminance)")
      ->check(CLI::IsMember({"channel", "hue", "desaturate"}));
  std::string methods;
  for (const ToneOperator* tone_operator : tone_operators())
    methods += fmt::format("{}{}: {}", methods.empty() ? "" : "; ", tone_operator->name(), tone_operator->help());
  cli.add_option("--method", method, methods);
  std::string ceiling, ldmin, fixation_weight;
  bool glare = false;
  cli.add_option("--ceiling", ceiling,
                 "histogram: how steep the curve may be: human (default; Ferwerda's thresholds, as pcond -h), "
                 "blackwell, or linear (never above the linear mapping's contrast)")
      ->check(CLI::IsMember({"human", "blackwell", "linear"}));
  cli.add_option("--ldmin", ldmin, "histogram: the display's lowest luminance, cd/m2 (default Ldmax/100)");
  cli.add_flag("--glare", glare,
               "add the veiling glare of bright foveal samples before the mapping (any method; pcond -v)");
  bool mesopic_colour = false, acuity = false, human = false;
  cli.add_flag("--mesopic-colour", mesopic_colour,
               "colour fades toward the rods' grey below 5 cd/m2, fully at 0.005 (pcond -c; any method)");
  cli.add_flag("--acuity", acuity,
               "blur the detail finer than the eye resolves where the fovea adapts to dim light (pcond -a; any "
               "method)");
  cli.add_flag("--human", human,
               "pcond -h: --method histogram with the human ceiling, --glare, --mesopic-colour and --acuity");
  cli.add_option("--fixation-weight", fixation_weight,
                 "the share 0..1 of the histogram taken from the --fixation discs (pcond -i)");
  cli.add_option("--visibility", visibility, "write a map of where the display keeps or loses visible contrast (PNG)");
  cli.add_option("--falsecolor", falsecolor, "write the luminance in false colour with a legend in cd/m2 (PNG)");
  cli.add_option("--range", range, "false-colour range MIN,MAX in cd/m2 (default: from the picture)");
  cli.add_option("--contours", contours,
                 "false colour: contour lines on the legend's inner values, at most N (on a smoothed luminance)")
      ->check(CLI::Range(0, max_contours));
  cli.add_option("--steps", steps,
                 fmt::format("false colour: at most N legend intervals, on round values (default {}, or "
                             "--contours + 1)",
                             default_legend_steps))
      ->check(CLI::Range(1, max_legend_steps));
  cli.add_option("--fc-scale", fc_scale, "false colour: log (default) or linear luminance scale")
      ->check(CLI::IsMember({"log", "linear"}));
  cli.add_option("--legend", legend, "false colour: the legend at the bottom (default), right, or none")
      ->check(CLI::IsMember({"bottom", "right", "none"}));
  cli.add_option("--legend-height", legend_height, "false colour: the bottom legend's height in pixels")
      ->check(CLI::Range(std::int64_t{8}, std::int64_t{4096}));
  cli.add_option("--legend-width", legend_width, "false colour: the right-hand legend's width in pixels")
      ->check(CLI::Range(std::int64_t{8}, std::int64_t{4096}));
  cli.add_option("--html", html, "write a self-contained HTML report page");
  std::string viewer, viewer_size;
  cli.add_option("--viewer", viewer, "write the interactive viewer page (HTML): click to fixate, hover to probe cd/m2");
  cli.add_option("--viewer-size", viewer_size,
                 fmt::format("the viewer page's picture: at most N pixels on its long side, 0 or full for all "
                             "(default {})",
                             ConvertRequest{}.viewer_size));
  cli.add_option("--report", report, "write a JSON report to FILE, or - for standard output");

  // Hidden (no group): the build writes the installed man page and
  // completions with these, from this very table (documentation.hpp).
  // wardtone info's table, for its section and its completions.
  CLI::App info;
  InfoArguments info_unused;
  add_info_options(info, info_unused);
  cli.add_flag_callback("--help-man", [&cli, &info] {
       std::fputs(man_page(cli, info).c_str(), stdout);
       throw CLI::Success();
     })->group("");
  cli.add_option_function<std::string>("--completion", [&cli, &info](const std::string& shell) {
       std::fputs(completion_script(cli, info, shell).c_str(), stdout);
       throw CLI::Success();
     })->check(CLI::IsMember({"bash", "zsh", "fish"}))->group("");

  cli.allow_extras();
  try {
    cli.parse(static_cast<int>(arguments.size()), arguments.data());
  } catch (const CLI::Success& success) {  // --help and --version
    return {std::nullopt, std::nullopt, false, cli.exit(success)};
  } catch (const CLI::ParseError& error) {
    // A mistyped option also leaves a required INPUT or a value unmatched:
    // the mistake is the one to name.
    try {
      refuse_unknown_options(cli, "wardtone --help");
    } catch (const UsageError& unknown) {
      print_error("", unknown.message());
      return {std::nullopt, std::nullopt, false, 2};
    }
    print_error("", std::string(error.what()) + " (see wardtone --help)");
    return {std::nullopt, std::nullopt, false, 2};
  }

  try {
    refuse_unknown_options(cli, "wardtone --help");
    if (view_mode) {
      if (!output_directory.empty()) throw UsageError("", "view makes one page: give -o PAGE, not -O");
      if (!viewer.empty()) throw UsageError("", "view: the page is -o PAGE; --viewer is for conversions");
      if (job.output.empty()) {
        if (inputs.front() == "-") throw UsageError("", "view: standard input needs -o PAGE");
        job.output = std::filesystem::path(inputs.front()).stem().string() + ".html";
      }
      viewer = job.output;
    }
    if (job.output.empty() && output_directory.empty() && !(sequence_given && !sequence.video.empty()))
      throw UsageError("", "give -o OUTPUT for one picture or -O DIR for several");
    if (inputs.size() > 1 && output_directory.empty() && !sequence_given)
      throw UsageError("", "several inputs need -O DIR (one output each), not -o");
    if (!inputs.empty()) job.input = inputs.front();
    if (!quiet) job.on_warning = print_warning;
    if (!output_directory.empty()) {
      job.output = output_directory + "/batch.png";  // named per file below
      if (job.output_format.empty()) job.output_format = "png";
    }
    apply_reader_options(reader_text, job.reader);
    // The library parses the settings (option_text::settings), as it does
    // for every front end under the same names; the display comes first, so
    // that --ldmax, --lda and --bits given with it overrule its preset.
    std::vector<std::pair<std::string, std::string>> given;
    if (bits_flag->count() > 0) given.emplace_back("bits", std::to_string(bits));
    using Setting = std::pair<const char*, const std::string*>;
    for (const auto& [name, text] : std::initializer_list<Setting>{{"display", &display},
                                                                   {"icc", &icc},
                                                                   {"intent", &intent},
                                                                   {"ldmax", &ldmax},
                                                                   {"lda", &lda},
                                                                   {"adapt", &adapt},
                                                                   {"region", &region},
                                                                   {"fixation", &fixation},
                                                                   {"fovea", &fovea},
                                                                   {"fov", &fov},
                                                                   {"exclude-above", &exclude_above},
                                                                   {"scale", &scale},
                                                                   {"calibrate", &calibrate},
                                                                   {"encode", &encode},
                                                                   {"clip", &clip},
                                                                   {"method", &method},
                                                                   {"ceiling", &ceiling},
                                                                   {"ldmin", &ldmin},
                                                                   {"fixation-weight", &fixation_weight}})
      if (!text->empty()) given.emplace_back(name, *text);
    if (glare) given.emplace_back("glare", "on");
    if (mesopic_colour) given.emplace_back("mesopic-colour", "on");
    if (acuity) given.emplace_back("acuity", "on");
    if (human) given.emplace_back("human", "on");
    job.settings = option_text::settings(given);
    for (const auto& [name, flag] : format_flags)
      if (flag->count() > 0) job.format_options[name] = format_values[name];
    if (!report.empty()) job.report_path = report;
    if (!visibility.empty()) job.visibility_path = visibility;
    if (!falsecolor.empty()) job.falsecolor_path = falsecolor;
    if (!html.empty()) job.html_path = html;
    FalseColorSettings& false_colour = job.falsecolor;
    if (!fc_scale.empty()) false_colour.scale = option_text::false_color_scale(fc_scale);
    if (!range.empty()) false_colour.range = option_text::luminance_range(range, false_colour.scale);
    false_colour.contours = contours;
    false_colour.steps = steps;
    if (!legend.empty()) false_colour.legend = option_text::legend_placement(legend);
    if (legend_height && false_colour.legend != LegendPlacement::bottom)
      throw UsageError("", "--legend-height sizes the bottom legend; --legend right takes --legend-width");
    if (legend_width && false_colour.legend != LegendPlacement::right)
      throw UsageError("", "--legend-width sizes the right-hand legend (--legend right); a bottom legend takes "
                           "--legend-height");
    false_colour.legend_size = legend_height ? legend_height : legend_width;
    if (!viewer.empty()) job.viewer_path = viewer;
    if (!viewer_size.empty()) job.viewer_size = viewer_size_option(viewer_size);
    if (sequence_given) {
      if (!output_directory.empty()) throw UsageError("", "a sequence names its outputs with -o PATTERN, not -O");
      return {std::nullopt, std::nullopt, quiet, 0, picture_threads,
              make_sequence_job(step.value_or(SequenceStep::whole), job, inputs, sequence, quiet)};
    }
    if ((job.visibility_path || job.falsecolor_path || job.html_path) && !output_directory.empty())
      throw UsageError("", "--visibility, --falsecolor and --html name one file each; convert one picture with -o");
    if (job.viewer_path && !output_directory.empty())
      throw UsageError("", "--viewer names one file; convert one picture with -o");
    if (recursive && output_directory.empty()) throw UsageError("", "-r takes folders of pictures for -O DIR");
    if (!output_directory.empty()) {
      Batch batch = make_batch(job, batch_inputs(inputs, recursive), output_directory, threads, quiet);
      check_batch(batch.jobs, batch.report_path);
      make_output_folders(batch, output_directory, quiet);
      return {std::nullopt, std::move(batch), quiet, 0, picture_threads};
    }
    refuse_binary_on_terminal(job, force);
    if (!view_mode) check_request(job);
  } catch (const UsageError& error) {
    print_error(error.subject(), error.message());
    return {std::nullopt, std::nullopt, quiet, 2};
  } catch (const Error& error) {  // an --icc profile that cannot be read
    print_error(error.subject(), error.message());
    return {std::nullopt, std::nullopt, quiet, 1};
  }
  return {std::move(job), std::nullopt, quiet, 0, picture_threads, std::nullopt, view_mode};
}

}  // namespace wardtone::app
