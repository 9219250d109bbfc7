// SPDX-License-Identifier: MIT
// The shared library's jxl::make_writer: the writer itself is in the module
// libwardtone_jxl (jxl_writer.cpp), opened on the first JPEG XL output so that
// every other run is spared loading libjxl and what it brings.
#include "modules/module_loader.hpp"
#include "wardtone/formats/jxl.hpp"

namespace wardtone::jxl {

std::unique_ptr<ImageWriter> make_writer(ByteSink& output, const WriterSettings& settings) {
  auto* make = modules::function<ImageWriter*(ByteSink&, const WriterSettings&)>(
      "jxl", "wardtone_jxl_make_writer", output.name(), "JPEG XL output", "libjxl");
  return std::unique_ptr<ImageWriter>(make(output, settings));
}

}  // namespace wardtone::jxl
