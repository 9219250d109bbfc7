// SPDX-License-Identifier: MIT
#include "wardtone/convert.hpp"

#include <fmt/format.h>
#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <memory>

#include "convert/extra_outputs.hpp"
#include "convert/output_check.hpp"
#include "pipeline/report.hpp"
#include "wardtone/core/errors.hpp"
#include "wardtone/io/output_file.hpp"
#include "wardtone/version.hpp"

namespace wardtone {
namespace {

// check_request compared the names before anything was opened; this
// compares the file actually opened, should the name have changed hands since.
void refuse_to_overwrite_input(const InputFile& input, const std::string& output) {
  if (output == "-" || input.inode() == 0) return;
  struct stat status {};
  if (::stat(output.c_str(), &status) == 0 && status.st_dev == input.device() && status.st_ino == input.inode())
    throw UsageError(output, "is the input picture; choose another output");
}

// Errors of the picture name the input when they name nothing else.
template <typename Work>
auto about_input(const std::string& input, Work&& work) {
  try {
    return work();
  } catch (Error& error) {
    if (error.subject().empty()) error.set_subject(input);
    throw;
  }
}

std::string sixteen_bit_formats() {
  std::vector<std::string_view> names;
  for (const FormatRow* row : format_table())
    if (row->writes() && row->holds_16_bits) names.push_back(row->name);
  std::string text;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) text += i + 1 == names.size() ? " or " : ", ";
    text += names[i];
  }
  return text;
}

}  // namespace

const FormatRow& output_format_of(const ConvertRequest& request) {
  if (!request.output_format.empty()) {
    const FormatRow* row = find_format(request.output_format);
    if (!row || !row->writes())
      throw UsageError("--format", fmt::format("'{}' is not one of {}", request.output_format, output_format_names()));
    return *row;
  }
  if (request.output == "-") return *find_format("png");
  const FormatRow* row = output_format_for_path(request.output);
  if (!row)
    throw UsageError(request.output, fmt::format("cannot tell the output format from the extension; use --format ({})",
                                                 output_format_names()));
  return *row;
}

void check_request(const ConvertRequest& request) {
  const FormatRow& format = output_format_of(request);
  const int bits = request.settings.encoding.bits;
  if (!format.linear_float() && !format.holds_16_bits && !format.holds_10_and_12_bits && bits != 8)
    throw UsageError("--bits", fmt::format("{} holds 8 bits per sample; use {} for {}", format.name,
                                           sixteen_bit_formats(), bits));
  if (!format.linear_float() && (bits == 16 ? !format.holds_16_bits
                                            : bits != 8 && !((bits == 10 || bits == 12) && format.holds_10_and_12_bits)))
    throw UsageError("--bits", fmt::format("{} does not hold {} bits per sample; give --bits {}", format.name, bits,
                                           format.holds_10_and_12_bits ? "8, 10 or 12" : "8 or 16"));
  // The viewer page maps the picture itself: every operator, but none of
  // the pixel adjustments that come before them.
  const VisibilitySettings& visibility = request.settings.visibility;
  if (request.viewer_path &&
      (visibility.glare || visibility.mesopic_colour || visibility.fixation_weight || visibility.acuity))
    throw UsageError("--viewer", fmt::format("the page maps no veil, no mesopic colour, no fixation weight and no "
                                             "loss of acuity; it cannot show {}",
                                             visibility.glare            ? "--glare"
                                             : visibility.mesopic_colour ? "--mesopic-colour"
                                             : visibility.acuity         ? "--acuity"
                                                                         : "--fixation-weight"));
  std::vector<detail::NamedOutput> outputs;
  if (request.output_sink == nullptr) outputs.push_back({"-o", request.output});
  if (request.report_path) outputs.push_back({"--report", *request.report_path});
  if (request.visibility_path) outputs.push_back({"--visibility", *request.visibility_path});
  if (request.falsecolor_path) outputs.push_back({"--falsecolor", *request.falsecolor_path});
  if (request.html_path) outputs.push_back({"--html", *request.html_path});
  if (request.viewer_path) outputs.push_back({"--viewer", *request.viewer_path});
  detail::check_outputs(outputs, {request.input});
}

void check_batch(const std::vector<ConvertRequest>& jobs, const std::optional<std::string>& report_path) {
  std::vector<detail::NamedOutput> outputs;
  std::vector<std::string> inputs;
  for (const ConvertRequest& job : jobs) {
    check_request(job);
    outputs.push_back({job.input + "'s output", job.output});
    inputs.push_back(job.input);
  }
  if (report_path) outputs.push_back({"--report", *report_path});
  detail::check_outputs(outputs, inputs);
}

namespace {

// The request's input, opened as every conversion opens it.
InputFile open_input(const ConvertRequest& request) {
  // Standard input, a pipe or a device is spooled to a file: no further than
  // a picture within --max-pixels could need, and never past the library's
  // ceiling (/dev/zero would otherwise fill the temporary folder).
  const std::uint64_t spool_limit = std::min(spool_limit_for(request.reader.max_pixels), default_spool_limit);
  // A stream that starts like no picture is refused before it is copied.
  const auto known_start = [&](std::span<const unsigned char> first_bytes) {
    require_readable_start(request.input, first_bytes);
  };
  return InputFile::open(request.input, spool_limit, default_writer_wait, known_start);
}

// HDR outputs hold linear display values: no transfer function applies.
ToneMapSettings settings_for_output(const ConvertRequest& request) {
  ToneMapSettings settings = request.settings;
  if (output_format_of(request).linear_float()) settings.encoding.transfer.kind = TransferFunction::Kind::linear;
  return settings;
}

MeasuredPicture measure_opened(InputFile input, const ConvertRequest& request) {
  const auto start = std::chrono::steady_clock::now();
  if (request.output_sink == nullptr) refuse_to_overwrite_input(input, request.output);
  if (request.report_path) refuse_to_overwrite_input(input, *request.report_path);
  return about_input(request.input, [&] {
    MeasuredPicture picture;
    picture.reader = open_image(std::move(input), request.reader);
    picture.mapping = analyse(*picture.reader, settings_for_output(request));
    picture.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return picture;
  });
}

}  // namespace

MeasuredPicture measure_picture(const ConvertRequest& request) {
  check_request(request);
  return measure_opened(open_input(request), request);
}

ConvertResult convert(const ConvertRequest& request) { return convert(measure_picture(request), request); }

ConvertResult convert(InputFile input, const ConvertRequest& request) {
  check_request(request);
  return convert(measure_opened(std::move(input), request), request);
}

ConvertResult convert(MeasuredPicture picture, const ConvertRequest& request) {
  const auto start = std::chrono::steady_clock::now();
  check_request(request);
  const FormatRow& format = output_format_of(request);

  ImageReader& reader = *picture.reader;
  ConvertResult result;
  result.mapping = request.adjust_mapping ? about_input(request.input, [&] { return request.adjust_mapping(picture.mapping); })
                                          : std::move(picture.mapping);
  const Mapping& mapping = result.mapping;
  if (request.on_warning)
    for (const std::string& warning : mapping.warnings) request.on_warning(request.input, warning);

  // Every output is opened before the long pass so that none appears
  // unless all can be written.
  std::unique_ptr<OutputFile> image_file;
  if (request.output_sink == nullptr)
    image_file = std::make_unique<OutputFile>(
        request.output, format.needs_seekable_output ? OutputAccess::seekable : OutputAccess::sequential);
  ByteSink& image = request.output_sink ? *request.output_sink : *image_file;
  std::unique_ptr<OutputFile> report_file;
  if (request.report_path && *request.report_path != "-") report_file = std::make_unique<OutputFile>(*request.report_path);

  WriterRequest writing;
  writing.width = mapping.info.width;
  writing.height = mapping.info.height;
  writing.encoding = mapping.encoding;
  writing.software = std::string("wardtone ") + version_string;
  writing.description = mapping.description();
  writing.attributes = mapping.attributes();
  writing.radiance_exposure = mapping.radiance_exposure();
  writing.options = request.format_options;
  auto writer = make_image_writer(image, format, writing);
  detail::ExtraOutputs extras(request, mapping);
  RunReport report{request.input, request.output, std::string(format.name), mapping, {}, 0.0, {}};
  about_input(request.input, [&] {
    const auto observers = extras.observers();
    result.render = render(reader, mapping, *writer, observers);
    return 0;
  });
  report.render = result.render;
  extras.finish();
  result.thumbnail_png = extras.thumbnail_png();
  report.extra_fields = extras.report_fields();
  report.seconds = picture.seconds + std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  result.report_json = report_json(report);
  if (report_file) report_file->write(result.report_json.data(), result.report_json.size());
  // All or nothing: standard output cannot be taken back, so it goes first
  // (a full disk behind it stops the run before any file appears); the
  // renames come last, when everything is written.
  if (request.report_path == "-") write_report("-", result.report_json);
  if (image_file) image_file->commit();
  extras.commit();
  if (report_file) report_file->commit();
  return result;
}

std::string batch_report_json(const std::vector<BatchOutcome>& outcomes) {
  nlohmann::ordered_json array = nlohmann::ordered_json::array();
  for (const BatchOutcome& outcome : outcomes) {
    if (outcome.error.empty())
      array.push_back(nlohmann::ordered_json::parse(outcome.report_json));
    else
      array.push_back({{"input", outcome.input}, {"output", outcome.output}, {"error", outcome.error}});
  }
  return json_text(std::move(array));
}

void write_report(const std::string& path, const std::string& text) {
  if (path != "-") {
    OutputFile file(path);
    file.write(text.data(), text.size());
    file.commit();
    return;
  }
  // A full disk or a closed pipe behind standard output is an error, not a lost report.
  if (std::fwrite(text.data(), 1, text.size(), stdout) != text.size() || std::fflush(stdout) != 0)
    throw IoError("-", fmt::format("cannot write the report to standard output: {}", std::strerror(errno)));
}

}  // namespace wardtone
