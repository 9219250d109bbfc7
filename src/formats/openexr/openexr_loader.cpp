// SPDX-License-Identifier: MIT
// The shared library's OpenEXR entries: the reader and writer are in the
// module libwardtone_openexr (every exr_*.cpp), opened on the first OpenEXR
// file a run reads or writes, so that every other run is spared loading
// OpenEXR, Imath, Iex and IlmThread: about 1.4 ms of every start.
#include "formats/openexr/exr_open.hpp"
#include "modules/module_loader.hpp"
#include "wardtone/formats/openexr.hpp"

namespace wardtone::openexr {

std::unique_ptr<ImageReader> detail::open_reader(InputFile input, const ReaderSettings& settings,
                                                 std::size_t band_bytes) {
  auto* open = modules::function<ImageReader*(InputFile&, const ReaderSettings&, std::size_t)>(
      "openexr", "wardtone_openexr_open_reader", input.name(), "OpenEXR input", "OpenEXR");
  return std::unique_ptr<ImageReader>(open(input, settings, band_bytes));
}

std::unique_ptr<ImageReader> open_reader(InputFile input, const ReaderSettings& settings) {
  return detail::open_reader(std::move(input), settings, detail::default_band_bytes);
}

std::unique_ptr<ImageWriter> make_writer(ByteSink& output, const WriterSettings& settings) {
  auto* make = modules::function<ImageWriter*(ByteSink&, const WriterSettings&)>(
      "openexr", "wardtone_openexr_make_writer", output.name(), "OpenEXR output", "OpenEXR");
  return std::unique_ptr<ImageWriter>(make(output, settings));
}

}  // namespace wardtone::openexr
