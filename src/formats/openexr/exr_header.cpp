// SPDX-License-Identifier: MIT
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfChromaticities.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfMultiView.h>
#include <OpenEXR/ImfPartType.h>
#include <OpenEXR/ImfStandardAttributes.h>
#include <OpenEXR/ImfTileDescription.h>
#include <OpenEXR/ImfVersion.h>

#include <algorithm>
#include <charconv>
#include <climits>
#include <cmath>
#include <limits>
#include <optional>
#include <set>
#include <string>
#include <utility>

#include "formats/openexr/exr_detail.hpp"
#include "wardtone/core/errors.hpp"
#include "wardtone/formats/openexr.hpp"

namespace wardtone::openexr {

namespace detail {
namespace {

struct Extent {
  std::int64_t x0 = 0, y0 = 0, x1 = -1, y1 = -1;  // inclusive, as OpenEXR's Box2i
  std::int64_t width() const { return x1 - x0 + 1; }
  std::int64_t height() const { return y1 - y0 + 1; }
};

Extent extent_of(const Imath::Box2i& box) { return {box.min.x, box.min.y, box.max.x, box.max.y}; }

std::string describe(const Extent& e) { return describe_box(e.x0, e.y0, e.x1, e.y1); }

// "part 3 ("depth_left"): " in multi-part files, nothing otherwise.
std::string part_label(const FileHeaders& headers, int part) {
  if (headers.parts.size() < 2) return {};
  const Imf::Header& header = headers.parts[static_cast<std::size_t>(part)];
  std::string label = "part " + std::to_string(part);
  if (header.hasName()) label += " (\"" + header.name() + "\")";
  return label + ": ";
}

void check_window(const Extent& e, const char* what, const std::string& label, const std::string& subject) {
  if (e.width() < 1 || e.height() < 1) throw CorruptInput(subject, label + what + " " + describe(e) + " is empty");
  if (e.width() > max_side || e.height() > max_side ||
      static_cast<double>(e.width()) * static_cast<double>(e.height()) > static_cast<double>(max_pixels))
    throw LimitExceeded(subject, label + what + " " + describe(e) + " is " + std::to_string(e.width()) + " x " +
                                     std::to_string(e.height()) +
                                     " pixels; at most 2^31 a side and 2^40 pixels in all are read");
}

std::size_t sample_bytes(Imf::PixelType type) { return type == Imf::HALF ? 2 : 4; }

std::int64_t ceil_div(std::int64_t a, std::int64_t b) { return (a + b - 1) / b; }

// The sizes below divide by the sampling factors; the library checks them
// only when it opens the part, after these checks.
void check_sampling(const Imf::Header& header, const std::string& label, const std::string& subject) {
  for (auto it = header.channels().begin(); it != header.channels().end(); ++it) {
    const Imf::Channel& channel = it.channel();
    if (channel.xSampling < 1 || channel.ySampling < 1)
      throw CorruptInput(subject, label + "channel " + std::string(it.name()) + " has a sampling factor below 1");
  }
}

// Bytes of one decoded scanline of the data window, every channel (a
// subsampled channel counts on the lines that hold it, so this is the most).
double bytes_per_line(const Imf::Header& header, std::int64_t width) {
  double bytes = 0.0;
  for (auto it = header.channels().begin(); it != header.channels().end(); ++it) {
    const Imf::Channel& channel = it.channel();
    bytes += static_cast<double>(sample_bytes(channel.type)) * static_cast<double>(ceil_div(width, channel.xSampling));
  }
  return bytes;
}

double raw_bytes(const Imf::Header& header, const Extent& data) {
  double bytes = 0.0;
  for (auto it = header.channels().begin(); it != header.channels().end(); ++it) {
    const Imf::Channel& channel = it.channel();
    bytes += static_cast<double>(sample_bytes(channel.type)) *
             static_cast<double>(ceil_div(data.width(), channel.xSampling)) *
             static_cast<double>(ceil_div(data.height(), channel.ySampling));
  }
  return bytes;
}

// Entries of the part's chunk offset table, at least: level 0 alone for
// multi-resolution files, the chunkCount attribute where it says more.
double offset_table_entries(const Imf::Header& header, PartKind kind, const Extent& data, const std::string& label,
                            const std::string& subject) {
  double entries = 0.0;
  if (kind == PartKind::tiled) {
    const Imf::TileDescription& tiles = header.tileDescription();
    if (tiles.xSize < 1 || tiles.ySize < 1 || tiles.xSize > INT_MAX || tiles.ySize > INT_MAX)
      throw CorruptInput(subject, label + "tile size " + std::to_string(tiles.xSize) + " x " +
                                      std::to_string(tiles.ySize) + " is empty");
    entries = static_cast<double>(ceil_div(data.width(), std::int64_t{tiles.xSize})) *
              static_cast<double>(ceil_div(data.height(), std::int64_t{tiles.ySize}));
  } else {
    entries = static_cast<double>(ceil_div(data.height(), chunk_lines(header, PartKind::scanline)));
  }
  if (header.hasChunkCount()) {
    if (header.chunkCount() < 0) throw CorruptInput(subject, label + "negative chunkCount");
    entries = std::max(entries, static_cast<double>(header.chunkCount()));
  }
  return entries;
}

bool same_as(const Imf::Chromaticities& c, const Primaries& p) {
  auto eq = [](float a, double b) { return a == static_cast<float>(b); };
  return eq(c.red.x, p.red.x) && eq(c.red.y, p.red.y) && eq(c.green.x, p.green.x) && eq(c.green.y, p.green.y) &&
         eq(c.blue.x, p.blue.x) && eq(c.blue.y, p.blue.y) && eq(c.white.x, p.white.x) && eq(c.white.y, p.white.y);
}

std::string channel_list(const Imf::Header& header) {
  std::string names;
  for (auto it = header.channels().begin(); it != header.channels().end(); ++it) {
    if (!names.empty()) names += ", ";
    names += it.name();
  }
  return names.empty() ? "none" : names;
}

std::string quoted_name(const std::string& name) { return "\"" + name + "\""; }

// "; its layers are A, B (--layer NAME)" when a part has layers with colour.
std::string layer_hint(const Imf::Header& header) {
  const std::vector<std::string> layers = colour_layers(header);
  if (layers.empty()) return {};
  std::string list;
  for (const std::string& layer : layers) list += (list.empty() ? "" : ", ") + quoted_name(layer);
  return "; its layers are " + list + " (--layer NAME)";
}

}  // namespace

double decimal_value(float value) {
  if (!std::isfinite(value)) return static_cast<double>(value);
  char text[32];
  const auto written = std::to_chars(std::begin(text), std::end(text), value);
  double result = static_cast<double>(value);
  std::from_chars(std::begin(text), written.ptr, result);
  return result;
}

namespace {

// Value sizes of the attribute types whose values the library reads at a
// fixed length, whatever the size field says.
std::optional<std::uint64_t> fixed_value_size(const std::string& type) {
  // clang-format off
  static const std::pair<const char*, std::uint64_t> sizes[] = {
      {"box2i", 16}, {"box2f", 16}, {"chromaticities", 32}, {"compression", 1}, {"deepImageState", 1},
      {"double", 8}, {"envmap", 1}, {"float", 4}, {"int", 4}, {"keycode", 28}, {"lineOrder", 1},
      {"m33f", 36}, {"m33d", 72}, {"m44f", 64}, {"m44d", 128}, {"rational", 8}, {"tiledesc", 9},
      {"timecode", 8}, {"v2i", 8}, {"v2f", 8}, {"v2d", 16}, {"v3i", 12}, {"v3f", 12}, {"v3d", 24}};
  // clang-format on
  for (const auto& [name, size] : sizes)
    if (type == name) return size;
  return std::nullopt;
}

// Imf::Header::readFrom allocates the values of strings, string vectors,
// previews, float vectors and unknown types by their size fields before
// reading them (a string is resized, and so cleared, first): a file of 60
// bytes could make it allocate and touch 2 GiB. So the attribute list of
// the header that starts here is walked first, as the library will read
// it (fixed-size values and channel lists by their own lengths, the rest
// by their size fields), and a size field larger than the rest of the file
// is refused. The library then parses the same bytes; whatever else is
// wrong with them is left for it to report.
class AttributeWalk {
 public:
  AttributeWalk(InputStream& stream, const std::string& subject)
      : stream_(stream), subject_(subject), end_(stream.size()) {}

  void check_header() {
    const std::uint64_t start = stream_.tellg();
    std::string name, type;
    while (read_name(name, end_) && !name.empty() && read_name(type, end_) && end_ - stream_.tellg() >= 4) {
      const std::int32_t size = read_int();
      if (size < 0) break;
      const std::uint64_t value = stream_.tellg();
      const std::uint64_t left = end_ - value;
      std::uint64_t length = static_cast<std::uint64_t>(size);
      if (const std::optional<std::uint64_t> fixed = fixed_value_size(type)) {
        length = *fixed;
      } else if (type == "chlist") {
        const std::optional<std::uint64_t> used = channel_list_bytes();
        if (!used) break;
        length = *used;
      } else if (length > left) {
        fail(name,
             "claims " + std::to_string(size) + " bytes, but the file has only " + std::to_string(left) + " left");
      } else if (type == "idmanifest" && length < 4) {
        fail(name, "of type idmanifest has " + std::to_string(length) + " bytes, too few for its own size field");
      }
      if (length > left) break;
      stream_.seekg(value + length);
    }
    stream_.seekg(start);
  }

 private:
  [[noreturn]] void fail(std::string name, const std::string& what) const {
    for (char& c : name)
      if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f) c = '?';
    throw CorruptInput(subject_, "OpenEXR header: attribute \"" + name + "\" " + what);
  }

  // A NUL-terminated name of at most Imf::Name::MAX_LENGTH (255) bytes
  // before `limit`; false without one.
  bool read_name(std::string& name, std::uint64_t limit) {
    name.clear();
    for (;;) {
      if (stream_.tellg() >= limit) return false;
      char c = 0;
      stream_.read(&c, 1);
      if (c == 0) return true;
      if (name.size() == 255) return false;
      name.push_back(c);
    }
  }

  std::int32_t read_int() {
    unsigned char field[4] = {};
    stream_.read(reinterpret_cast<char*>(field), sizeof field);
    return static_cast<std::int32_t>(static_cast<std::uint32_t>(field[0]) | static_cast<std::uint32_t>(field[1]) << 8 |
                                     static_cast<std::uint32_t>(field[2]) << 16 |
                                     static_cast<std::uint32_t>(field[3]) << 24);
  }

  // Bytes of the channel list from here as the library reads it (names,
  // 16 bytes of fields each, an empty name to end); nullopt when the file
  // ends first.
  std::optional<std::uint64_t> channel_list_bytes() {
    const std::uint64_t start = stream_.tellg();
    std::string channel;
    while (read_name(channel, end_)) {
      if (channel.empty()) return stream_.tellg() - start;
      if (end_ - stream_.tellg() < 16) break;
      stream_.seekg(stream_.tellg() + 16);
    }
    return std::nullopt;
  }

  InputStream& stream_;
  const std::string& subject_;
  std::uint64_t end_;
};

}  // namespace

FileHeaders read_headers(InputStream& stream, const std::string& subject) {
  FileHeaders headers;
  unsigned char start[8] = {};
  stream.seekg(0);
  if (stream.size() < sizeof start) throw CorruptInput(subject, "OpenEXR header: the file ends after its magic number");
  stream.read(reinterpret_cast<char*>(start), sizeof start);
  headers.version =
      static_cast<int>(static_cast<std::uint32_t>(start[4]) | static_cast<std::uint32_t>(start[5]) << 8 |
                       static_cast<std::uint32_t>(start[6]) << 16 | static_cast<std::uint32_t>(start[7]) << 24);
  const int version = headers.version;
  if (Imf::getVersion(version) != Imf::EXR_VERSION)
    throw Unsupported(subject, "OpenEXR file format version " + std::to_string(Imf::getVersion(version)) +
                                   " (only version 2 exists)");
  if (!Imf::supportsFlags(Imf::getFlags(version)))
    throw Unsupported(subject, "OpenEXR header: unknown feature flags in the version field");
  if (Imf::isTiled(version) && Imf::isMultiPart(version))
    throw CorruptInput(subject, "OpenEXR header: both the single-part tiled and the multi-part flag are set");

  // The library's own loop (MultiPartInputFile): headers until an empty one,
  // which in a multi-part file is the lone zero byte that ends the list.
  for (;;) {
    Imf::Header header;
    int header_version = version;
    AttributeWalk(stream, subject).check_header();
    header.readFrom(stream, header_version);
    if (header.readsNothing()) break;
    headers.parts.push_back(std::move(header));
    if (!Imf::isMultiPart(version)) break;
  }
  if (headers.parts.empty()) throw CorruptInput(subject, "OpenEXR header: the file holds no header");
  return headers;
}

PartKind part_kind(const Imf::Header& header, int version) {
  if (!Imf::isMultiPart(version)) {
    if (Imf::isNonImage(version)) return PartKind::unsupported;
    return Imf::isTiled(version) ? PartKind::tiled : PartKind::scanline;
  }
  if (!header.hasType()) return PartKind::unsupported;
  if (header.type() == Imf::SCANLINEIMAGE) return PartKind::scanline;
  if (header.type() == Imf::TILEDIMAGE) return PartKind::tiled;
  return PartKind::unsupported;
}

int chunk_lines(const Imf::Header& header, PartKind kind) {
  if (kind == PartKind::tiled) return static_cast<int>(std::clamp(header.tileDescription().ySize, 1u, 1u << 30));
  switch (header.compression()) {
    case Imf::ZIP_COMPRESSION:
    case Imf::PXR24_COMPRESSION:
      return 16;
    case Imf::PIZ_COMPRESSION:
    case Imf::B44_COMPRESSION:
    case Imf::B44A_COMPRESSION:
    case Imf::DWAA_COMPRESSION:
      return 32;
    case Imf::DWAB_COMPRESSION:
      return 256;
    default:
      return 1;
  }
}

std::vector<std::string> colour_layers(const Imf::Header& header) {
  std::set<std::string> layers;
  for (auto it = header.channels().begin(); it != header.channels().end(); ++it) {
    const std::string name = it.name();
    const auto dot = name.rfind('.');
    if (dot == std::string::npos || dot == 0) continue;
    const std::string last = name.substr(dot + 1);
    if (last == "R" || last == "G" || last == "B" || last == "Y") layers.insert(name.substr(0, dot));
  }
  return {layers.begin(), layers.end()};
}

std::optional<ChannelChoice> choose_channels(const Imf::Header& header, const std::string& layer) {
  const Imf::ChannelList& channels = header.channels();
  // ImfMultiView's convention: a channel without a view prefix belongs to
  // the default view, the first one listed; some writers spell it out.
  std::vector<std::string> prefixes{""};
  if (!layer.empty())
    prefixes = {layer + "."};
  else if (Imf::hasMultiView(header) && !Imf::multiView(header).empty())
    prefixes.push_back(Imf::multiView(header).front() + ".");

  for (const std::string& prefix : prefixes) {
    auto has = [&](const char* name) { return channels.findChannel(prefix + name) != nullptr; };
    ChannelChoice choice;
    const char* rgb[3] = {"R", "G", "B"};
    int present = 0;
    for (int c = 0; c < 3; ++c) present += has(rgb[c]) ? 1 : 0;

    if (present >= 2) {
      choice.mode = ColourMode::rgb;
      for (int c = 0; c < 3; ++c) {
        if (has(rgb[c])) {
          choice.names[static_cast<std::size_t>(c)] = prefix + rgb[c];
        } else {
          choice.warnings.push_back("channel " + prefix + rgb[c] + " is missing; it reads as 0");
        }
      }
      return choice;
    }
    if (has("Y") && (has("RY") || has("BY"))) {
      choice.mode = ColourMode::luminance_chroma;
      choice.layer = prefix.empty() ? std::string() : prefix.substr(0, prefix.size() - 1);
      return choice;
    }
    if (has("Y")) {
      choice.mode = ColourMode::luminance;
      choice.names[0] = prefix + "Y";
      return choice;
    }
    if (present == 1) {
      // A lone colour channel (WideFloatRange.exr's G, v1.7.test.tiled.exr's
      // G) carries no hue: it is taken as luminance, the only reading under
      // which the picture has a meaning of its own.
      choice.mode = ColourMode::luminance;
      for (const char* name : rgb)
        if (has(name)) choice.names[0] = prefix + name;
      choice.warnings.push_back("only channel " + choice.names[0] + " holds colour; it is read as luminance (grey)");
      return choice;
    }
  }
  return std::nullopt;
}

int choose_part(const FileHeaders& headers, const std::string& requested, const std::string& subject,
                const std::string& layer) {
  const int count = static_cast<int>(headers.parts.size());
  auto readable = [&](int part) {
    const Imf::Header& header = headers.parts[static_cast<std::size_t>(part)];
    return part_kind(header, headers.version) != PartKind::unsupported && choose_channels(header, layer).has_value();
  };

  if (requested.empty()) {
    for (int part = 0; part < count; ++part)
      if (readable(part)) return part;
    if (!layer.empty()) {
      std::string hints;
      for (const Imf::Header& header : headers.parts) hints = hints.empty() ? layer_hint(header) : hints;
      throw InvalidSetting("--layer", "no layer " + quoted_name(layer) + " with colour channels in " + subject +
                                          (hints.empty() ? "; it has no layers" : hints));
    }
    if (count == 1)
      throw Unsupported(subject, part_kind(headers.parts[0], headers.version) == PartKind::unsupported
                                     ? "OpenEXR deep or unknown image type, which this program does not read"
                                     : "no colour channels (R, G, B, Y or RY/BY); the channels are " +
                                           channel_list(headers.parts[0]) + layer_hint(headers.parts[0]));
    throw Unsupported(subject,
                      "none of the " + std::to_string(count) + " parts holds colour channels (R, G, B, Y or RY/BY)");
  }

  int chosen = -1;
  for (int part = 0; part < count && chosen < 0; ++part) {
    const Imf::Header& header = headers.parts[static_cast<std::size_t>(part)];
    if (header.hasName() && header.name() == requested) chosen = part;
  }
  if (chosen < 0 && std::all_of(requested.begin(), requested.end(), [](char c) { return c >= '0' && c <= '9'; })) {
    int index = -1;
    const auto [end, error] = std::from_chars(requested.data(), requested.data() + requested.size(), index);
    if (error == std::errc() && end == requested.data() + requested.size() && index < count) chosen = index;
  }
  if (chosen < 0) {
    std::string list;
    constexpr int listed = 16;
    for (int part = 0; part < std::min(count, listed); ++part) {
      const Imf::Header& header = headers.parts[static_cast<std::size_t>(part)];
      list += (part == 0 ? "" : ", ") + std::to_string(part);
      if (header.hasName()) list += " \"" + header.name() + "\"";
    }
    if (count > listed) list += ", ...";
    throw InvalidSetting("--part", "no part \"" + requested + "\" in " + subject + "; its parts are " + list);
  }
  const Imf::Header& header = headers.parts[static_cast<std::size_t>(chosen)];
  const std::string label = "part " + std::to_string(chosen) + (header.hasName() ? " \"" + header.name() + "\"" : "");
  if (part_kind(header, headers.version) == PartKind::unsupported)
    throw Unsupported(subject, label + " is of type \"" + (header.hasType() ? header.type() : "unknown") +
                                   "\", which this program does not read");
  if (!choose_channels(header, layer)) {
    if (!layer.empty())
      throw InvalidSetting("--layer", "no layer " + quoted_name(layer) + " with colour channels in " + label +
                                          " of " + subject + layer_hint(header));
    throw InvalidSetting("--part", label + " of " + subject +
                                       " has no colour channels (R, G, B, Y or RY/BY); its "
                                       "channels are " +
                                       channel_list(header) + layer_hint(header));
  }
  return chosen;
}

void check_limits(const FileHeaders& headers, int part, std::uint64_t file_size, const std::string& subject) {
  // The library reads every part's offset table when it opens the file, so
  // every part's windows are checked and the tables must fit together.
  double table_bytes = 0.0;
  for (int p = 0; p < static_cast<int>(headers.parts.size()); ++p) {
    const Imf::Header& header = headers.parts[static_cast<std::size_t>(p)];
    const std::string label = part_label(headers, p);
    const Extent data = extent_of(header.dataWindow());
    check_window(extent_of(header.displayWindow()), "display window", label, subject);
    check_window(data, "data window", label, subject);
    PartKind kind = part_kind(header, headers.version);
    if (kind == PartKind::tiled && !header.hasTileDescription())
      throw CorruptInput(subject, label + "a tiled part without a tile description");
    if (kind == PartKind::unsupported) kind = PartKind::scanline;  // deep: one entry per chunk of lines, too
    table_bytes += 8.0 * offset_table_entries(header, kind, data, label, subject);
  }
  if (table_bytes > static_cast<double>(file_size))
    throw CorruptInput(subject, "the file (" + std::to_string(file_size) +
                                    " bytes) is too short to hold the chunk offset table its header implies (" +
                                    std::to_string(static_cast<std::int64_t>(table_bytes)) + " bytes)");

  const Imf::Header& header = headers.parts[static_cast<std::size_t>(part)];
  const std::string label = part_label(headers, part);
  const Extent data = extent_of(header.dataWindow());
  const Extent display = extent_of(header.displayWindow());

  // A data window far outside the display window (an offset of 8e8 pixels
  // in comp_bad_pos_bounds_pxr24.exr) puts both on an image plane no real
  // picture has; the plane is held to the same limits as a window.
  const Extent plane{std::min(data.x0, display.x0), std::min(data.y0, display.y0), std::max(data.x1, display.x1),
                     std::max(data.y1, display.y1)};
  if (plane.width() > max_side || plane.height() > max_side ||
      static_cast<double>(plane.width()) * static_cast<double>(plane.height()) > static_cast<double>(max_pixels))
    throw LimitExceeded(subject, label + "the data window " + describe(data) +
                                     " lies too far from the display window " + describe(display) +
                                     ": together they span " + std::to_string(plane.width()) + " x " +
                                     std::to_string(plane.height()) + " pixels, more than the 2^40 allowed");

  const PartKind kind = part_kind(header, headers.version);
  if (kind == PartKind::tiled) {
    const Imf::TileDescription& tiles = header.tileDescription();
    if (tiles.xSize > static_cast<unsigned>(max_tile_side) || tiles.ySize > static_cast<unsigned>(max_tile_side) ||
        static_cast<double>(tiles.xSize) * static_cast<double>(tiles.ySize) > static_cast<double>(max_tile_pixels))
      throw LimitExceeded(subject, label + "tiles of " + std::to_string(tiles.xSize) + " x " +
                                       std::to_string(tiles.ySize) + " pixels are larger than this program reads");
  }

  check_sampling(header, label, subject);
  const double raw = raw_bytes(header, data);
  if (raw > static_cast<double>(max_compression_ratio) * static_cast<double>(file_size))
    throw CorruptInput(
        subject, label + "a data window of " + std::to_string(data.width()) + " x " + std::to_string(data.height()) +
                     " pixels (" + std::to_string(static_cast<std::int64_t>(raw)) +
                     " bytes of samples) cannot be stored in a file of " + std::to_string(file_size) + " bytes");
  // Pixels outside the data window cost no bytes at all, so the display
  // window is held to the same ratio: 761 bytes must not become a
  // 40001 x 40001 picture of black.
  const double displayed = raw_bytes(header, display);
  if (displayed > static_cast<double>(max_compression_ratio) * static_cast<double>(file_size))
    throw LimitExceeded(subject, label + "a display window of " + std::to_string(display.width()) + " x " +
                                     std::to_string(display.height()) + " pixels (" +
                                     std::to_string(static_cast<std::int64_t>(displayed)) +
                                     " bytes of samples) from a file of " + std::to_string(file_size) +
                                     " bytes: more than " + std::to_string(max_compression_ratio) +
                                     " to one, as only a decompression bomb is");

  const double chunk = bytes_per_line(header, data.width()) * chunk_lines(header, kind);
  if (chunk > static_cast<double>(max_chunk_bytes))
    throw LimitExceeded(subject, label + "one block of " + std::to_string(chunk_lines(header, kind)) +
                                     " scanlines holds " + std::to_string(static_cast<std::int64_t>(chunk)) +
                                     " bytes; at most 1 GiB is decoded at a time");
}

Primaries to_primaries(const Imf::Header& header) {
  if (!Imf::hasChromaticities(header)) return srgb_primaries;
  const Imf::Chromaticities& c = Imf::chromaticities(header);
  for (const Primaries& known : {srgb_primaries, xyz_primaries, radiance_primaries})
    if (same_as(c, known)) return known;
  return Primaries{{decimal_value(c.red.x), decimal_value(c.red.y)},
                   {decimal_value(c.green.x), decimal_value(c.green.y)},
                   {decimal_value(c.blue.x), decimal_value(c.blue.y)},
                   {decimal_value(c.white.x), decimal_value(c.white.y)}};
}

}  // namespace detail
}  // namespace wardtone::openexr
