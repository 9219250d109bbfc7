// SPDX-License-Identifier: MIT
#include "convert.hpp"

#include <fmt/format.h>
#include <sys/stat.h>

#include <chrono>
#include <cstdio>
#include <memory>

#include "wardtone/core/errors.hpp"
#include "wardtone/formats/png.hpp"
#include "wardtone/formats/radiance.hpp"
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
      "n={:.6g}, encode={}, bits={}, clip={}",
      analysis.lwa, to_string(settings.adaptation.kind), analysis.ldmax, analysis.lda, analysis.m, analysis.n,
      settings.encoding.transfer.name(), settings.encoding.bits,
      settings.encoding.clip == ClipMode::hue ? "hue" : "channel");
}

}  // namespace

void convert(const Job& job) {
  const auto start = std::chrono::steady_clock::now();
  InputFile input = InputFile::open(job.input);
  refuse_to_overwrite_input(input, job.output);
  if (job.report_path) refuse_to_overwrite_input(input, *job.report_path);

  auto reader = radiance::open_reader(std::move(input));
  Analysis analysis;
  try {
    analysis = analyse(*reader, job.settings);
  } catch (Error& error) {
    if (error.subject().empty()) error.set_subject(job.input);
    throw;
  }
  for (const std::string& warning : analysis.warnings)
    std::fprintf(stderr, "wardtone: warning: %s: %s\n", job.input.c_str(), warning.c_str());

  // Both outputs are opened before the long pass so that neither appears
  // unless both can be written.
  OutputFile image(job.output);
  std::unique_ptr<OutputFile> report_file;
  if (job.report_path && *job.report_path != "-") report_file = std::make_unique<OutputFile>(*job.report_path);

  png::WriterSettings png_settings;
  png_settings.width = analysis.info.width;
  png_settings.height = analysis.info.height;
  png_settings.bits = job.settings.encoding.bits;
  png_settings.transfer = job.settings.encoding.transfer;
  png_settings.text = {{"Software", std::string("wardtone ") + version_string},
                       {"Comment", parameters_text(analysis, job.settings)}};
  auto writer = png::make_writer(image, png_settings);
  RunReport report{job.input, job.output, "png", job.settings, analysis, {}, 0.0};
  report.render = render(*reader, analysis, job.settings.encoding, *writer);
  image.commit();
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  if (!job.report_path) return;
  std::string json = report_json(report);
  if (report_file) {
    report_file->write(json.data(), json.size());
    report_file->commit();
  } else {
    std::fwrite(json.data(), 1, json.size(), stdout);
    std::fflush(stdout);
  }
}

}  // namespace wardtone::app
