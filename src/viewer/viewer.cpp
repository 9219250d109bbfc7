// SPDX-License-Identifier: MIT
#include "wardtone/viewer.hpp"

#include <fmt/format.h>

#include <charconv>

#include "wardtone/core/errors.hpp"
#include "wardtone/io/byte_sink.hpp"

namespace wardtone {
namespace {

// The display codes of `view`: the pass makes them, no one needs them.
class DiscardSink final : public ByteSink {
 public:
  const std::string& name() const override { return name_; }
  void write(const void*, std::size_t) override {}

 private:
  std::string name_ = "(none)";
};

}  // namespace

ConvertResult view(ConvertRequest request) {
  if (!request.viewer_path) throw UsageError("", "view: name the page with -o PAGE");
  DiscardSink nowhere;
  request.output_sink = &nowhere;
  // PPM: the writer that costs least, with no option of its own.
  request.output_format = "ppm";
  request.output.clear();
  return convert(request);
}

std::int64_t viewer_size_option(const std::string& text) {
  if (text == "full") return 0;
  std::int64_t size = -1;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), size);
  if (error != std::errc() || end != text.data() + text.size() || size < 0)
    throw UsageError("--viewer-size", fmt::format("expected a whole number of pixels, 0 or full, not '{}'", text));
  return size;
}

}  // namespace wardtone
