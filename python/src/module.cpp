// SPDX-License-Identifier: MIT
// The extension behind `import wardtone`: numpy arrays and paths in, the
// library's own analyse(), render(), convert() and BlockStatistics behind.
// Keyword arguments become the command line's (name, text) pairs in
// wardtone/__init__.py, so the options are parsed by the library's
// option_text::settings() with the command line's checks and messages.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <array>
#include <atomic>
#include <charconv>
#include <cstdint>
#include <fstream>
#include <initializer_list>
#include <iterator>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <tuple>
#include <utility>
#include <vector>

#include "array_io.hpp"
#include "pipeline/report.hpp"
#include "wardtone/convert.hpp"
#include "wardtone/core/errors.hpp"
#include "wardtone/formats/format_table.hpp"
#include "wardtone/formats/memory_image.hpp"
#include "wardtone/io/input_file.hpp"
#include "wardtone/option_text.hpp"
#include "wardtone/pipeline/block_statistics.hpp"
#include "wardtone/pipeline/mapping.hpp"
#include "wardtone/pipeline/sequence.hpp"
#include "wardtone/pipeline/tone_map.hpp"
#include "wardtone/setting_text.hpp"
#include "wardtone/viewer.hpp"

namespace py = pybind11;

namespace wardtone::python {
namespace {

using Options = std::vector<std::pair<std::string, std::string>>;

// Arrays that had to be converted before use; tests read it to prove that
// C-contiguous float32 and float64 arrays are used in place.
std::atomic<std::int64_t> array_copies{0};

// Pixels are processed without the GIL, so that other Python threads run
// meanwhile. Each such stretch records whether this thread still held it,
// which tests read (_gil_held_in_pixel_work) to prove it did not.
std::atomic<bool> gil_held_in_pixel_work{false};

class PixelWork {
 public:
  PixelWork() { gil_held_in_pixel_work = PyGILState_Check() != 0; }

 private:
  py::gil_scoped_release release_;
};

// What the command line names in its message when the library leaves the
// subject empty: the input.
template <typename F>
auto naming(const std::string& subject, F&& work) {
  try {
    return work();
  } catch (Error& error) {
    if (error.subject().empty() && dynamic_cast<UsageError*>(&error) == nullptr) error.set_subject(subject);
    throw;
  }
}

// An H×W×3 array of float32 or float64 values in C order, as given when it
// is one already, else converted once.
struct Pixels {
  py::array array;
  bool doubles = false;
  std::int64_t height = 0, width = 0;
};

Pixels pixels_of(const py::handle& object) {
  py::array array = py::array::ensure(object);
  if (!array) throw py::value_error("image: expected a numpy array (or anything numpy.asarray takes)");
  // A list or another buffer became an array just now: that is its one conversion.
  const bool made = !py::isinstance<py::array>(object);
  if (array.ndim() != 3 || array.shape(2) != 3)
    throw py::value_error("image: expected an H×W×3 array of RGB values, not one of shape " +
                          std::string(py::str(py::getattr(array, "shape"))));
  Pixels pixels;
  const bool contiguous = (array.flags() & py::array::c_style) != 0;
  if (contiguous && array.dtype().is(py::dtype::of<float>())) {
    pixels.array = array;
    array_copies += made ? 1 : 0;
  } else if (contiguous && array.dtype().is(py::dtype::of<double>())) {
    pixels.array = array;
    pixels.doubles = true;
    array_copies += made ? 1 : 0;
  } else {
    pixels.array = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(array);
    if (!pixels.array) throw py::value_error("image: the array's values are not numbers");
    ++array_copies;
  }
  pixels.height = array.shape(0);
  pixels.width = array.shape(1);
  if (pixels.height <= 0 || pixels.width <= 0) throw py::value_error("image: the array holds no pixel");
  return pixels;
}

// What an array holds: absolute values (cd/m² with to_absolute 1) in the
// given primaries, sRGB/Rec. 709 unless told.
ImageInfo array_info(const Pixels& pixels, const std::optional<std::array<double, 8>>& primaries) {
  ImageInfo info;
  info.width = pixels.width;
  info.height = pixels.height;
  info.format = "array";
  info.primaries = srgb_primaries;
  if (primaries) {
    const auto& p = *primaries;
    info.primaries = Primaries{{p[0], p[1]}, {p[2], p[3]}, {p[4], p[5]}, {p[6], p[7]}};
  }
  return info;
}

std::unique_ptr<ImageReader> array_reader(const Pixels& pixels, const ImageInfo& info) {
  const auto count = static_cast<std::size_t>(pixels.height * pixels.width * 3);
  if (pixels.doubles) return std::make_unique<Float64RowsReader>(info, static_cast<const double*>(pixels.array.data()));
  return std::make_unique<MemoryImageReader>(info, std::span(static_cast<const float*>(pixels.array.data()), count));
}

// The command line's whole-number options, with the checks and messages of
// its parser (CLI11): a range of whole numbers ...
std::int64_t whole_in_range(const std::string& text, const std::string& name, std::int64_t least, std::int64_t most) {
  std::int64_t value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size() || value < least || value > most)
    throw UsageError("--" + name,
                     "Value " + text + " not in range " + std::to_string(least) + " to " + std::to_string(most));
  return value;
}

// ... and a positive number, which must then be whole.
std::int64_t positive_whole(const std::string& text, const std::string& name) {
  constexpr double least = std::numeric_limits<double>::min(), most = std::numeric_limits<double>::max();
  double number = 0.0;
  const char* last = text.data() + text.size();
  const auto [end, error] = std::from_chars(text.data(), last, number);
  if (error != std::errc() || end != last || !(number >= least && number <= most))
    throw UsageError("--" + name,
                     "Value " + text + " not in range " + std::to_string(least) + " to " + std::to_string(most));
  std::int64_t value = 0;
  const auto [whole_end, whole_error] = std::from_chars(text.data(), last, value);
  if (whole_error != std::errc() || whole_end != last)
    throw UsageError("", "Could not convert: --" + name + " = " + text);
  return value;
}

// How a file is read (the command line's --part, --layer, --memory-budget,
// --max-pixels, --view, --units, --crop, --downsample, --resize), by name.
using ReaderChoice = std::map<std::string, std::string>;

ReaderOptions reader_options(const ReaderChoice& choice) {
  ReaderOptions options;
  for (const auto& [name, value] : choice) {
    if (name == "part") {
      options.exr_part = value;
    } else if (name == "layer") {
      options.exr_layer = value;
    } else if (name == "memory-budget") {
      options.memory_budget = static_cast<std::size_t>(whole_in_range(value, name, 0, std::int64_t{1} << 20)) << 20;
    } else if (name == "max-pixels") {
      options.max_pixels = positive_whole(value, name);
    } else if (name == "view") {
      options.view = value;
    } else if (name == "units") {
      if (value != "absolute" && value != "relative")
        throw UsageError("--units", value + " not in {absolute,relative}");
      options.absolute = option_text::absolute_units(value);
    } else if (name == "crop") {
      options.reduction.crop = option_text::region(value, "--crop");
    } else if (name == "downsample") {
      options.reduction.downsample = positive_whole(value, name);
    } else if (name == "resize") {
      options.reduction.resize = option_text::picture_size(value, "--resize");
    } else {
      throw std::invalid_argument("unknown reader option " + name);
    }
  }
  if (options.reduction.downsample != 1 && options.reduction.resize)
    throw UsageError("", "--downsample and --resize both set the size; give one of them");
  return options;
}

std::unique_ptr<ImageReader> path_reader(const std::string& path, const ReaderChoice& choice) {
  return open_image(InputFile::open(path), reader_options(choice));
}

// A choice among names (--units, --fc-scale, --legend), refused as the
// command line's parser refuses it.
void one_of(const std::string& text, const std::string& name, std::initializer_list<std::string_view> names) {
  std::string list;
  for (const std::string_view choice : names) {
    if (choice == text) return;
    if (!list.empty()) list += ',';
    list += choice;
  }
  throw UsageError("--" + name, text + " not in {" + list + "}");
}

// The false-colour picture's options, as the command line takes them.
FalseColorSettings false_colour(const std::map<std::string, std::string>& given) {
  const auto text = [&](const char* name) -> std::optional<std::string> {
    const auto found = given.find(name);
    return found == given.end() ? std::nullopt : std::optional(found->second);
  };
  FalseColorSettings settings;
  if (const auto scale = text("fc-scale")) {
    one_of(*scale, "fc-scale", {"log", "linear"});
    settings.scale = option_text::false_color_scale(*scale);
  }
  if (const auto range = text("range")) settings.range = option_text::luminance_range(*range, settings.scale);
  if (const auto contours = text("contours"))
    settings.contours = static_cast<int>(whole_in_range(*contours, "contours", 0, max_contours));
  if (const auto steps = text("steps"))
    settings.steps = static_cast<int>(whole_in_range(*steps, "steps", 1, max_legend_steps));
  if (const auto legend = text("legend")) {
    one_of(*legend, "legend", {"bottom", "right", "none"});
    settings.legend = option_text::legend_placement(*legend);
  }
  const auto height = text("legend-height"), width = text("legend-width");
  if (height) settings.legend_size = whole_in_range(*height, "legend-height", 8, 4096);
  if (width) settings.legend_size = whole_in_range(*width, "legend-width", 8, 4096);
  if (height && settings.legend != LegendPlacement::bottom)
    throw UsageError("", "--legend-height sizes the bottom legend; --legend right takes --legend-width");
  if (width && settings.legend != LegendPlacement::right)
    throw UsageError("",
                     "--legend-width sizes the right-hand legend (--legend right); a bottom legend takes "
                     "--legend-height");
  return settings;
}

const std::vector<std::string> false_colour_names{"range",  "contours",      "steps",       "fc-scale",
                                                  "legend", "legend-height", "legend-width"};

// A writer's option (--png-level, --quality, ...) by its name, or nullptr.
const FormatOption* format_option(const std::string& name) {
  for (const FormatRow* row : format_table())
    for (const FormatOption& option : row->options)
      if (option.name == name) return &option;
  return nullptr;
}

// A gaze track (--fixation-file) travels to the sequence's tasks as its
// text and its path, which names it in messages.
using GazeText = std::optional<std::pair<std::string, std::string>>;

// Frame `number`'s points from the gaze track, set as the command line's
// sequence sets them on each frame's request.
void set_gaze(ToneMapSettings& settings, const GazeText& gaze, std::int64_t number) {
  if (gaze) settings.gaze.fixations = gaze_at(read_gaze_track(gaze->first, gaze->second), number);
}

// The result array for a mapping's encoding: codes, or linear floats.
py::array result_array(SampleType samples, std::int64_t height, std::int64_t width) {
  const std::vector<py::ssize_t> shape{height, width, 3};
  switch (samples) {
    case SampleType::uint8: return py::array_t<std::uint8_t>(shape);
    case SampleType::uint16: return py::array_t<std::uint16_t>(shape);
    case SampleType::float32: break;
  }
  return py::array_t<float>(shape);
}

SampleType samples_of(int bits) {
  return bits == 32 ? SampleType::float32 : bits == 16 ? SampleType::uint16 : SampleType::uint8;
}

// Maps every row of `reader` into a new array; the mapping's size is the
// reader's (a block of a larger picture takes the picture's mapping).
py::array render_array(ImageReader& reader, Mapping mapping, SampleType samples) {
  mapping.info.width = reader.info().width;
  mapping.info.height = reader.info().height;
  py::array out = result_array(samples, mapping.info.height, mapping.info.width);
  BufferWriter writer(samples, out.mutable_data(), static_cast<std::size_t>(mapping.info.width) * 3 *
                                                       (samples == SampleType::uint8 ? 1 : samples == SampleType::uint16 ? 2 : 4),
                      mapping.info.height);
  {
    PixelWork released;
    render(reader, mapping, writer);
  }
  return out;
}

// A mapping for Python: the library's value, and the statistics it came
// from when it came from BlockStatistics (they let it travel to other
// processes: a Dask worker rebuilds the same value from them).
struct PyMapping {
  Mapping mapping;
  py::object statistics = py::none();
};

struct PyStatistics {
  std::shared_ptr<BlockStatistics> statistics;
  Options options;
};

py::dict info_dict(const ImageInfo& info, const std::vector<std::string>& warnings) {
  py::dict d;
  d["width"] = info.width;
  d["height"] = info.height;
  d["format"] = info.format;
  d["units"] = info.absolute ? "absolute" : "relative";
  const Primaries& p = info.primaries;
  d["primaries"] = std::vector<double>{p.red.x, p.red.y, p.green.x, p.green.y, p.blue.x, p.blue.y, p.white.x, p.white.y};
  d["view"] = info.view;
  d["exposure"] = info.exposure;
  d["software"] = info.software;
  d["warnings"] = warnings;
  return d;
}

// The display encoding asked of apply(), over the mapping's own.
Mapping with_encoding(Mapping mapping, const std::optional<std::string>& encode, std::optional<int> bits,
                      const std::optional<std::string>& clip) {
  if (encode) mapping.encoding.transfer = option_text::transfer(*encode);
  if (bits) {
    if (*bits != 8 && *bits != 16 && *bits != 32)
      throw UsageError("--bits", "expected 8 or 16 (or 32 for linear floats), not '" + std::to_string(*bits) + "'");
    if (*bits != 32) mapping.encoding.bits = *bits;
  }
  if (clip) mapping.encoding.clip = option_text::clip(*clip);
  mapping.settings.encoding = mapping.encoding;
  return mapping;
}

// analyse() with the GIL released; the Python object is made after.
PyMapping analysed(ImageReader& reader, const ToneMapSettings& settings) {
  Mapping mapping;
  {
    PixelWork released;
    mapping = analyse(reader, settings);
  }
  return PyMapping{std::move(mapping)};
}

// Adds an array to block statistics, float64 rows rounded to float one by one.
void add_pixels(BlockStatistics& statistics, const Pixels& pixels, std::int64_t y, std::int64_t x) {
  {
    PixelWork released;
    const auto row = static_cast<std::size_t>(pixels.width) * 3;
    if (pixels.doubles) {
      std::vector<float> floats(row);
      const auto* data = static_cast<const double*>(pixels.array.data());
      for (std::int64_t r = 0; r < pixels.height; ++r) {
        for (std::size_t i = 0; i < row; ++i) floats[i] = static_cast<float>(data[static_cast<std::size_t>(r) * row + i]);
        statistics.add_block(x, y + r, pixels.width, floats);
      }
    } else {
      statistics.add_block(x, y, pixels.width,
                           std::span(static_cast<const float*>(pixels.array.data()),
                                     row * static_cast<std::size_t>(pixels.height)));
    }
  }
}

PyStatistics statistics_of(const py::handle& block, std::int64_t y, std::int64_t x, std::int64_t height,
                           std::int64_t width, const Options& options) {
  const Pixels pixels = pixels_of(block);
  ImageInfo info = array_info(pixels, std::nullopt);
  info.width = width > 0 ? width : pixels.width;
  info.height = height > 0 ? height : pixels.height;
  const ToneMapSettings settings = option_text::settings(options);
  auto statistics = naming("image", [&] { return std::make_shared<BlockStatistics>(info, settings); });
  add_pixels(*statistics, pixels, y, x);
  return {statistics, options};
}

}  // namespace
}  // namespace wardtone::python

PYBIND11_MODULE(_wardtone, module) {
  using namespace wardtone;
  using namespace wardtone::python;
  module.doc() = "wardtone's library for Python; use the `wardtone` package, which documents every call.";

  py::register_exception_translator([](std::exception_ptr error) {
    try {
      if (error) std::rethrow_exception(error);
    } catch (const IoError& e) {
      PyErr_SetString(PyExc_OSError, e.what());
    } catch (const Error& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });

  py::class_<PyMapping>(module, "Mapping",
                        "A picture's mapping (analyse(), mapping_from()): the world adaptation and Ward's factor "
                        "the display image is made with; to_dict() gives the report's figures.")
      .def_property_readonly(
          "lwa", [](const PyMapping& m) { return m.mapping.lwa; }, "Lwa, the world adaptation luminance in cd/m²")
      .def_property_readonly(
          "m", [](const PyMapping& m) { return m.mapping.m; },
          "Ward's scale factor m: display luminance = m × world luminance")
      .def_property_readonly(
          "n", [](const PyMapping& m) { return m.mapping.n; }, "m / Ldmax: display input (0..1) = n × world luminance")
      .def_property_readonly(
          "ldmax", [](const PyMapping& m) { return m.mapping.ldmax; }, "the display's maximum luminance, cd/m²")
      .def_property_readonly(
          "lda", [](const PyMapping& m) { return m.mapping.lda; }, "the display adaptation luminance, cd/m²")
      .def_property_readonly(
          "method", [](const PyMapping& m) { return std::string(m.mapping.method()); }, "the tone operator (--method)")
      .def_property_readonly(
          "warnings", [](const PyMapping& m) { return m.mapping.warnings; },
          "the reader's and the analysis's warnings, as the command line prints them")
      .def_property_readonly(
          "description", [](const PyMapping& m) { return m.mapping.description(); }, "the mapping in one line")
      .def_readonly("_statistics", &PyMapping::statistics)
      // The command line's report of a run with this mapping: to_dict()
      // keeps its keys, so Python and the report name each figure alike.
      .def("_report",
           [](const PyMapping& m) {
             return report_json(RunReport{"", "", "", m.mapping, {}, 0.0, {}});
           })
      .def("__repr__", [](const PyMapping& m) { return "<wardtone.Mapping " + m.mapping.description() + ">"; });

  py::class_<PyStatistics>(module, "Statistics")
      .def_property_readonly("pixels", [](const PyStatistics& s) { return s.statistics->pixels(); })
      .def_readonly("_options", &PyStatistics::options)
      .def_property_readonly("_size",
                             [](const PyStatistics& s) {
                               return std::pair{s.statistics->info().height, s.statistics->info().width};
                             })
      .def("merge",
           [](const PyStatistics& a, const PyStatistics& b) {
             if (a.options != b.options) throw py::value_error("Statistics.merge: the two were gathered with other options");
             auto merged = std::make_shared<BlockStatistics>(*a.statistics);
             merged->merge(*b.statistics);
             return PyStatistics{merged, a.options};
           })
      .def_property_readonly("needs_second_pass",
                             [](const PyStatistics& s) { return s.statistics->needs_second_pass(); })
      .def("second_pass_of",
           [](const PyStatistics& s, const py::handle& block, std::int64_t y, std::int64_t x) {
             const Pixels pixels = pixels_of(block);
             auto pass = std::make_shared<BlockStatistics>(s.statistics->second_pass());
             add_pixels(*pass, pixels, y, x);
             return PyStatistics{pass, s.options};
           })
      .def("_to_bytes",
           [](const PyStatistics& s) {
             const std::vector<std::uint8_t> bytes = s.statistics->to_bytes();
             return py::bytes(reinterpret_cast<const char*>(bytes.data()), bytes.size());
           })
      .def_static("_from_bytes", [](std::int64_t height, std::int64_t width, const Options& options,
                                    const py::bytes& bytes) {
        ImageInfo info;
        info.width = width;
        info.height = height;
        info.format = "array";
        info.primaries = srgb_primaries;
        const std::string_view view(bytes);
        auto statistics = std::make_shared<BlockStatistics>(BlockStatistics::from_bytes(
            info, option_text::settings(options),
            std::span(reinterpret_cast<const std::uint8_t*>(view.data()), view.size())));
        return PyStatistics{statistics, options};
      });

  module.def("_statistics_of", &statistics_of);
  module.def("_mapping_from", [](const py::object& statistics) {
    const auto& s = statistics.cast<const PyStatistics&>();
    return PyMapping{naming("image", [&] { return s.statistics->mapping(); }), statistics};
  });

  module.def("_read", [](const std::string& path, const ReaderChoice& choice) {
    return naming(path, [&] {
      std::unique_ptr<ImageReader> reader = path_reader(path, choice);
      const ImageInfo info = reader->info();
      py::array_t<float> out(std::vector<py::ssize_t>{info.height, info.width, 3});
      {
        PixelWork released;
        const auto count = static_cast<std::size_t>(info.height * info.width * 3);
        const std::span<float> values(out.mutable_data(), count);
        reader->read_rows(values);
        // cd/m² in the file's primaries: the file's units times its factors.
        for (std::size_t i = 0; i < count; ++i)
          values[i] = static_cast<float>(values[i] * info.to_absolute[i % 3]);
      }
      return std::pair{out, info_dict(info, info.warnings)};
    });
  });

  module.def("_analyse_path", [](const std::string& path, const Options& options, const ReaderChoice& choice) {
    const ToneMapSettings settings = option_text::settings(options);
    return naming(path, [&] {
      std::unique_ptr<ImageReader> reader = path_reader(path, choice);
      return analysed(*reader, settings);
    });
  });

  module.def("_analyse_array", [](const py::handle& image, const Options& options,
                                  const std::optional<std::array<double, 8>>& primaries) {
    const ToneMapSettings settings = option_text::settings(options);
    const Pixels pixels = pixels_of(image);
    return naming("image", [&] {
      std::unique_ptr<ImageReader> reader = array_reader(pixels, array_info(pixels, primaries));
      return analysed(*reader, settings);
    });
  });

  module.def("_apply", [](const PyMapping& mapping, const py::handle& image, const std::optional<std::string>& encode,
                          std::optional<int> bits, const std::optional<std::string>& clip,
                          const std::optional<std::array<double, 8>>& primaries) {
    const Pixels pixels = pixels_of(image);
    const Mapping m = with_encoding(mapping.mapping, encode, bits, clip);
    std::unique_ptr<ImageReader> reader = array_reader(pixels, array_info(pixels, primaries));
    return naming("image", [&] { return render_array(*reader, m, samples_of(bits.value_or(m.encoding.bits))); });
  });

  module.def("_tone_map_array", [](const py::handle& image, const Options& options,
                                   const std::optional<std::array<double, 8>>& primaries, std::optional<int> bits) {
    const ToneMapSettings settings = option_text::settings(options);
    const Pixels pixels = pixels_of(image);
    return naming("image", [&] {
      std::unique_ptr<ImageReader> reader = array_reader(pixels, array_info(pixels, primaries));
      const PyMapping mapping = analysed(*reader, settings);
      reader->restart();
      return render_array(*reader, mapping.mapping, samples_of(bits.value_or(mapping.mapping.encoding.bits)));
    });
  });

  module.def("_tone_map_path", [](const std::string& path, const Options& options, const ReaderChoice& choice,
                                  std::optional<int> bits) {
    ToneMapSettings settings = option_text::settings(options);
    return naming(path, [&] {
      std::unique_ptr<ImageReader> reader = path_reader(path, choice);
      Mapping mapping;
      {
        PixelWork released;
        mapping = analyse(*reader, settings);
      }
      return render_array(*reader, mapping, samples_of(bits.value_or(mapping.encoding.bits)));
    });
  });

  module.def("_convert", [](const std::string& input, const std::string& output, const Options& options,
                            const std::string& format, const ReaderChoice& choice,
                            const std::map<std::string, std::string>& extras, const std::optional<std::string>& plan,
                            const GazeText& gaze, const std::map<std::string, std::string>& output_values) {
    ConvertRequest request;
    request.input = input;
    request.output = output;
    request.output_format = format;
    request.settings = option_text::settings(options);
    request.reader = reader_options(choice);
    std::map<std::string, std::string> false_colour_values;
    for (const auto& [name, value] : output_values) {
      if (const FormatOption* option = format_option(name))
        request.format_options[name] = static_cast<int>(whole_in_range(value, name, option->min, option->max));
      else if (name == "viewer-size")
        request.viewer_size = viewer_size_option(value);
      else
        false_colour_values[name] = value;
    }
    request.falsecolor = false_colour(false_colour_values);
    const auto extra = [&](const char* name) -> std::optional<std::string> {
      const auto found = extras.find(name);
      return found == extras.end() ? std::nullopt : std::optional(found->second);
    };
    request.report_path = extra("report");
    request.visibility_path = extra("visibility");
    request.falsecolor_path = extra("falsecolor");
    request.html_path = extra("html");
    request.viewer_path = extra("viewer");
    return naming(input, [&] {
      // A sequence frame is shown with the plan's adapted state, as
      // wardtone apply shows it.
      std::optional<PlannedFrame> frame;
      if (plan) {
        const SequencePlan whole = read_plan(*plan, "the plan");
        const PlannedFrame* found = find_frame(whole, input);
        if (!found) throw UsageError(input, "is not a frame of the plan");
        frame = *found;
        set_gaze(request.settings, gaze, frame->statistics.number);
        request.adjust_mapping = [&frame](const Mapping& measured) { return adapted_mapping(measured, frame->adapted); };
      }
      PixelWork released;
      return convert(request).report_json;
    });
  });

  // The sequence's steps, as wardtone stats and plan take them.
  module.def("_frame_statistics", [](const std::string& path, std::int64_t number, const Options& options,
                                     const ReaderChoice& choice, const GazeText& gaze) {
    ConvertRequest request;
    request.settings = option_text::settings(options);
    set_gaze(request.settings, gaze, number);
    request.reader = reader_options(choice);
    return naming(path, [&] {
      PixelWork released;
      return statistics_line(measure_frame(path, number, request));
    });
  });
  // --fixation-file, read and checked once, before any task.
  module.def("_read_gaze_track", [](const std::string& path, const Options& options) {
    if (!option_text::settings(options).gaze.fixations.empty())
      throw UsageError("", "--fixation and --fixation-file: give one (a gaze track names every frame's points)");
    std::ifstream file(path, std::ios::binary);
    if (!file) throw IoError(path, "cannot open for reading");
    std::string text{std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>()};
    read_gaze_track(text, path);
    return text;
  });
  module.def("_plan_sequence", [](const std::string& lines, const std::string& temporal, std::optional<double> fps,
                                  std::optional<std::pair<double, double>> rate, std::optional<double> initial) {
    TemporalSettings settings;
    const std::optional<TemporalModel> model = temporal_model_from(temporal);
    if (!model) throw py::value_error("temporal: expected none, pattanaik or rate, not '" + temporal + "'");
    settings.model = *model;
    if (rate) std::tie(settings.rate_up, settings.rate_down) = *rate;
    settings.initial_adaptation = initial;
    return naming("the plan", [&] {
      std::vector<FrameStatistics> statistics = read_statistics(lines, "statistics");
      settings.fps = sequence_fps(fps, statistics);
      return plan_json(plan_sequence(std::move(statistics), settings));
    });
  });

  module.def("_setting_names", [] {
    const auto& names = option_text::setting_names();
    return std::vector<std::string>(names.begin(), names.end());
  });
  module.def("_reader_names", [] {
    return std::vector<std::string>{"part",  "layer", "memory-budget", "max-pixels", "view",
                                    "units", "crop",  "downsample",    "resize"};
  });
  // What convert() takes beyond the mapping's settings and the reader's:
  // the writers' options, the false-colour picture's and the viewer page's.
  module.def("_output_names", [] {
    std::vector<std::string> names = false_colour_names;
    names.emplace_back("viewer-size");
    for (const FormatRow* row : format_table())
      for (const FormatOption& option : row->options) names.emplace_back(option.name);
    return names;
  });

  module.def("_array_copies", [] { return array_copies.load(); });
  module.def("_gil_held_in_pixel_work", [] { return gil_held_in_pixel_work.load(); });
}
