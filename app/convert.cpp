// SPDX-License-Identifier: MIT
#include "convert.hpp"

#include <fmt/format.h>
#include <sys/stat.h>

#include <chrono>
#include <cstdio>
#include <memory>

#include "extra_outputs.hpp"
#include "wardtone/core/errors.hpp"
#include "wardtone/formats/registry.hpp"
#include "wardtone/io/input_file.hpp"
#include "wardtone/io/output_file.hpp"
#include "wardtone/pipeline/report.hpp"
#include "wardtone/version.hpp"

namespace wardtone::app {
namespace {

// A path can name the input through a symbolic or hard link: compare the files.
void refuse_to_overwrite_input(const InputFile& input, const std::string& output) {
  if (output == "-" || input.inode() == 0) return;
  struct stat status {};
  if (::stat(output.c_str(), &status) == 0 && status.st_dev == input.device() && status.st_ino == input.inode())
    throw UsageError(fmt::format("{}: is the input picture; choose another output", output));
}

std::string parameters_text(const Analysis& analysis, const ToneMapSettings& settings) {
  return fmt::format(
      "Ward contrast-based scale factor: Lwa={:.6g} cd/m2 ({}), Ldmax={:.6g} cd/m2, Lda={:.6g} cd/m2, m={:.6g}, "
      "n={:.6g}, scale={:.6g}, encode={}, bits={}, clip={}",
      analysis.lwa, to_string(settings.adaptation.kind), analysis.ldmax, analysis.lda, analysis.m, analysis.n,
      analysis.scale, settings.encoding.transfer.name(), settings.encoding.bits,
      settings.encoding.clip == ClipMode::hue ? "hue" : "channel");
}

// Radiance's tools divide by EXPOSURE to recover the original radiance, and
// the output holds n * 179 * radiance: so EXPOSURE = 179 n.
constexpr double radiance_efficacy = 179.0;

}  // namespace

std::string convert(const Job& job) {
  const auto start = std::chrono::steady_clock::now();
  InputFile input = InputFile::open(job.input);
  refuse_to_overwrite_input(input, job.output);
  if (job.report_path) refuse_to_overwrite_input(input, *job.report_path);

  std::unique_ptr<ImageReader> reader;
  Analysis analysis;
  try {
    reader = open_image(std::move(input), job.reader);
    analysis = analyse(*reader, job.settings);
  } catch (Error& error) {
    if (error.subject().empty()) error.set_subject(job.input);
    throw;
  }
  if (!job.quiet)
    for (const std::string& warning : analysis.warnings)
      std::fprintf(stderr, "wardtone: warning: %s: %s\n", job.input.c_str(), warning.c_str());

  // Both outputs are opened before the long pass so that neither appears
  // unless both can be written.
  OutputFile image(job.output, output_access(job.output_format));
  std::unique_ptr<OutputFile> report_file;
  if (job.report_path && *job.report_path != "-") report_file = std::make_unique<OutputFile>(*job.report_path);

  WriterOptions options;
  options.width = analysis.info.width;
  options.height = analysis.info.height;
  options.encoding = job.settings.encoding;
  options.jpeg_quality = job.jpeg_quality;
  options.png_compression_level = job.png_compression_level;
  options.radiance_exposure = radiance_efficacy * analysis.n;
  options.software = std::string("wardtone ") + version_string;
  options.parameters = parameters_text(analysis, job.settings);
  options.attributes = {{"wardtone_Lwa", fmt::format("{:.9g}", analysis.lwa)},
                        {"wardtone_Ldmax", fmt::format("{:.9g}", analysis.ldmax)},
                        {"wardtone_Lda", fmt::format("{:.9g}", analysis.lda)},
                        {"wardtone_n", fmt::format("{:.9g}", analysis.n)},
                        {"wardtone_encoding", job.settings.encoding.transfer.name()}};
  auto writer = make_image_writer(image, job.output_format, options);
  ExtraOutputs extras(job, analysis);
  RunReport report{job.input, job.output, to_string(job.output_format), job.settings, analysis, {}, 0.0, {}};
  try {
    const auto observers = extras.observers();
    report.render = render(*reader, analysis, job.settings.encoding, *writer, observers);
  } catch (Error& error) {
    if (error.subject().empty()) error.set_subject(job.input);
    throw;
  }
  image.commit();
  extras.commit(analysis, options.parameters);
  report.extra_fields = extras.report_fields();
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  std::string json = report_json(report);
  if (report_file) {
    report_file->write(json.data(), json.size());
    report_file->commit();
  } else if (job.report_path) {
    std::fwrite(json.data(), 1, json.size(), stdout);
    std::fflush(stdout);
  }
  return json;
}

}  // namespace wardtone::app
