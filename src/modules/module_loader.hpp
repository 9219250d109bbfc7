// SPDX-License-Identifier: MIT
#pragma once

// The codec modules: libavif, libjxl and cairo each bring dozens of shared
// libraries (AV1 encoders and decoders, abseil, X11, fontconfig) whose loading
// and relocation cost a run 10 to 15 ms before main(), though only a run that
// writes AVIF or JPEG XL, or draws a legend's text, uses them. In a shared build
// their wardtone code lives in modules beside libwardtone
// (libwardtone_NAME-VERSION.so) that are opened the first time they are needed.

#include <string>
#include <string_view>

namespace wardtone::modules {

/// The address of `symbol` in the module `name`, which is opened on the first
/// call (and never closed). The module is looked for in $WARDTONE_MODULE_DIR
/// when that is set, else in libwardtone's own folder. When it or a library it
/// needs cannot be loaded, throws Unsupported(subject, "FEATURE needs LIBRARY,
/// which could not be loaded: WHY"), one line.
void* entry(std::string_view name, const char* symbol, const std::string& subject, std::string_view feature,
            std::string_view library);

/// entry() as the function it is: `Function` is its type, e.g.
/// `ImageWriter*(ByteSink&, const WriterSettings&)`.
template <typename Function>
Function* function(std::string_view name, const char* symbol, const std::string& subject, std::string_view feature,
                   std::string_view library) {
  return reinterpret_cast<Function*>(entry(name, symbol, subject, feature, library));
}

/// The file name of module `name` in this build, e.g. "libwardtone_avif-1.0.0.so".
std::string file_name(std::string_view name);

}  // namespace wardtone::modules
