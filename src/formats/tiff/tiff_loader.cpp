// SPDX-License-Identifier: MIT
// The shared library's TIFF entries: the reader and writer are in the
// module libwardtone_tiff (tiff_client, tiff_reader, tiff_writer), opened on
// the first TIFF a run reads or writes, so that every other run is spared
// loading libtiff and the codecs it brings (libwebp, libzstd, liblzma,
// libLerc, libjbig, libdeflate): about 0.9 ms of every start.
#include "formats/tiff/tiff_detail.hpp"
#include "modules/module_loader.hpp"
#include "wardtone/formats/tiff.hpp"

namespace wardtone::tiff {
namespace {

template <typename Function>
Function* module_entry(const char* symbol, const std::string& subject, std::string_view feature) {
  return modules::function<Function>("tiff", symbol, subject, feature, "libtiff");
}

// The tests' counts: a reader of the module is asked through the module.
template <typename Result>
Result ask_reader(const char* symbol, const ImageReader& reader) {
  return module_entry<Result(const ImageReader&)>(symbol, "TIFF reader", "TIFF input")(reader);
}

}  // namespace

std::unique_ptr<ImageReader> open_reader(InputFile input, std::size_t memory_budget) {
  return detail::open_reader(std::move(input), detail::default_band_bytes, memory_budget);
}

std::unique_ptr<ImageReader> detail::open_reader(InputFile input, std::size_t band_bytes, std::size_t memory_budget) {
  auto* open = module_entry<ImageReader*(InputFile&, std::size_t, std::size_t)>("wardtone_tiff_open_reader",
                                                                               input.name(), "TIFF input");
  return std::unique_ptr<ImageReader>(open(input, band_bytes, memory_budget));
}

std::unique_ptr<ImageWriter> make_writer(ByteSink& output, const WriterSettings& settings) {
  auto* make = module_entry<ImageWriter*(ByteSink&, const WriterSettings&)>("wardtone_tiff_make_writer",
                                                                            output.name(), "TIFF output");
  return std::unique_ptr<ImageWriter>(make(output, settings));
}

std::int64_t detail::decoded_scanlines(const ImageReader& reader) {
  return ask_reader<std::int64_t>("wardtone_tiff_decoded_scanlines", reader);
}

std::int64_t detail::scanlines_decoded_in_parallel(const ImageReader& reader) {
  return ask_reader<std::int64_t>("wardtone_tiff_scanlines_decoded_in_parallel", reader);
}

bool detail::keeps_decoded_rows(const ImageReader& reader) {
  return ask_reader<bool>("wardtone_tiff_keeps_decoded_rows", reader);
}

}  // namespace wardtone::tiff
