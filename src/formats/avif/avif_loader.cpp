// SPDX-License-Identifier: MIT
// The shared library's avif::make_writer: the writer itself is in the module
// libwardtone_avif (avif_writer.cpp), opened on the first AVIF output so that
// every other run is spared loading libavif and what it brings.
#include "modules/module_loader.hpp"
#include "wardtone/formats/avif.hpp"

namespace wardtone::avif {

std::unique_ptr<ImageWriter> make_writer(ByteSink& output, const WriterSettings& settings) {
  auto* make = modules::function<ImageWriter*(ByteSink&, const WriterSettings&)>(
      "avif", "wardtone_avif_make_writer", output.name(), "AVIF output", "libavif");
  return std::unique_ptr<ImageWriter>(make(output, settings));
}

}  // namespace wardtone::avif
