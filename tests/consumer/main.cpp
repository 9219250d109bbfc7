// SPDX-License-Identifier: MIT
// Uses only the installed public headers. run_consumer_test.sh checks the
// printed lines.
#include <cstdio>

#if __has_include(<wardtone/wardtone.hpp>)
#include <wardtone/wardtone.hpp>  // the umbrella, once the install has it
#define WARDTONE_CONSUMER_UMBRELLA 1
#else
#define WARDTONE_CONSUMER_UMBRELLA 0
#endif
#include <wardtone/config.hpp>
#include <wardtone/core/ward.hpp>
#include <wardtone/version.hpp>

int main() {
  std::printf("version %s\n", wardtone::version_string);
  std::printf("umbrella %d\n", WARDTONE_CONSUMER_UMBRELLA);
  std::printf("codecs openexr=%d tiff=%d jpeg=%d cairo=%d\n", WARDTONE_WITH_OPENEXR, WARDTONE_WITH_TIFF,
              WARDTONE_WITH_JPEG, WARDTONE_WITH_CAIRO);
  std::printf("ward_multiplier(100, 50) = %.9f\n", wardtone::ward_multiplier(100.0, 50.0));
  return 0;
}
