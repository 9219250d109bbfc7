// SPDX-License-Identifier: MIT
#include "modules/module_loader.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <mutex>

#include "wardtone/core/errors.hpp"
#include "wardtone/version.hpp"

namespace wardtone::modules {
namespace {

std::string module_folder() {
  if (const char* folder = std::getenv("WARDTONE_MODULE_DIR"); folder != nullptr && *folder != '\0') return folder;
  // libwardtone's own path: the modules are installed (and built) beside it, wherever the prefix is.
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&module_folder), &info) != 0 && info.dli_fname != nullptr)
    return std::filesystem::path(info.dli_fname).parent_path().string();
  return {};
}

// dlerror's text ends without a newline but may name the whole path; one line either way.
std::string one_line(const char* text) {
  std::string line = text != nullptr ? text : "unknown error";
  for (char& c : line)
    if (c == '\n' || c == '\r') c = ' ';
  return line;
}

}  // namespace

std::string file_name(std::string_view name) {
  return "libwardtone_" + std::string(name) + "-" + std::string(version_string) + ".so";
}

void* entry(std::string_view name, const char* symbol, const std::string& subject, std::string_view feature,
            std::string_view library) {
  // A handle per module, opened once for the whole process: conversions on
  // several threads (batches, Python) may ask at the same time.
  static std::mutex mutex;
  static std::map<std::string, void*, std::less<>> handles;
  const std::scoped_lock lock(mutex);
  auto found = handles.find(name);
  if (found == handles.end()) {
    const std::string folder = module_folder();
    const std::string path = folder.empty() ? file_name(name) : (std::filesystem::path(folder) / file_name(name)).string();
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (handle == nullptr)
      throw Unsupported(subject, std::string(feature) + " needs " + std::string(library) +
                                     ", which could not be loaded: " + one_line(dlerror()));
    found = handles.emplace(std::string(name), handle).first;
  }
  dlerror();
  void* address = dlsym(found->second, symbol);
  if (address == nullptr)
    throw Unsupported(subject, std::string(feature) + ": " + file_name(name) + " lacks " + symbol + ": " +
                                   one_line(dlerror()));
  return address;
}

}  // namespace wardtone::modules
