// SPDX-License-Identifier: MIT
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "fuzz_harness.hpp"

namespace {

// One folder per process for the PNG outputs: they are never committed, so
// each input's temporary is removed again and the folder stays empty.
std::string folder;
std::string output_path;

void remove_folder() { ::rmdir(folder.c_str()); }

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const char* base = std::getenv("TMPDIR");
  std::string pattern = std::string(base != nullptr && *base != '\0' ? base : "/tmp") + "/wardtone-fuzz-XXXXXX";
  if (::mkdtemp(pattern.data()) == nullptr) {
    std::perror("fuzz_pipeline: mkdtemp");
    std::exit(1);
  }
  folder = pattern;
  output_path = folder + "/out.png";
  std::atexit(remove_folder);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  wardtone::fuzz::fuzz_target("pipeline", data, size, output_path);
  return 0;
}
