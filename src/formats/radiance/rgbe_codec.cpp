// SPDX-License-Identifier: MIT
#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "formats/radiance/radiance_detail.hpp"
#include "simd/cpu.hpp"
#include "wardtone/core/errors.hpp"
#include "wardtone/formats/radiance.hpp"

namespace wardtone::radiance {

static_assert(sizeof(Rgbe) == 4, "scanlines are decoded through the bytes of Rgbe arrays");

namespace detail {

std::uint64_t min_scanline_bytes(std::int64_t length) {
  std::uint64_t bytes = 4;
  for (auto rest = static_cast<std::uint64_t>(length - 1); rest > 0; rest >>= 8) bytes += 4;
  return bytes;
}

bool starts_new_rle_scanline(std::span<const unsigned char> bytes, std::int64_t width) {
  // ScanlineDecoder::decode's test for a new-RLE line.
  return width >= min_rle_width && width <= max_rle_width && bytes.size() >= 4 && bytes[0] == 2 && bytes[1] == 2 &&
         (bytes[2] & 0x80) == 0 && (bytes[2] << 8 | bytes[3]) == width;
}

std::size_t new_rle_scanline_bytes(std::span<const unsigned char> bytes, std::int64_t width) {
  // ScanlineDecoder's walk over the codes without the stores: a run is one
  // byte, a literal its length.
  if (!starts_new_rle_scanline(bytes, width)) return 0;
  const auto pixels = static_cast<std::size_t>(width);
  std::size_t at = 4;
  for (int component = 0; component < 4; ++component) {
    for (std::size_t done = 0; done < pixels;) {
      if (at >= bytes.size()) return 0;
      const std::uint8_t code = bytes[at++];
      const std::size_t run = code > 128 ? code & 127u : code;
      if (done + run > pixels) return 0;
      at += code > 128 ? 1 : run;
      done += run;
    }
  }
  return at <= bytes.size() ? at : 0;
}

std::string quote(std::string_view text, std::size_t limit) {
  static constexpr char hex[] = "0123456789abcdef";
  std::string quoted;
  for (unsigned char c : text) {
    if (quoted.size() >= limit) {
      quoted += "...";
      break;
    }
    if (c >= 0x20 && c < 0x7f && c != '\\') {
      quoted += static_cast<char>(c);
    } else if (c == '\t') {
      quoted += "\\t";
    } else {
      quoted += "\\x";
      quoted += hex[c >> 4];
      quoted += hex[c & 15];
    }
  }
  return quoted;
}

namespace {

// Four planes of `width` bytes (r, g, b, e) into pixels.
void interleave_planes(const std::uint8_t* planes, std::size_t width, Rgbe* pixels) {
  const std::uint8_t* red = planes;
  const std::uint8_t* green = red + width;
  const std::uint8_t* blue = green + width;
  const std::uint8_t* exponent = blue + width;
  std::size_t i = 0;
#if defined(__SSE2__)
  for (; i + 16 <= width; i += 16) {
    auto load = [&](const std::uint8_t* plane) { return _mm_loadu_si128(reinterpret_cast<const __m128i*>(plane + i)); };
    const __m128i r = load(red), g = load(green), b = load(blue), e = load(exponent);
    const __m128i rg_low = _mm_unpacklo_epi8(r, g), rg_high = _mm_unpackhi_epi8(r, g);
    const __m128i be_low = _mm_unpacklo_epi8(b, e), be_high = _mm_unpackhi_epi8(b, e);
    auto* out = reinterpret_cast<__m128i*>(pixels + i);
    _mm_storeu_si128(out, _mm_unpacklo_epi16(rg_low, be_low));
    _mm_storeu_si128(out + 1, _mm_unpackhi_epi16(rg_low, be_low));
    _mm_storeu_si128(out + 2, _mm_unpacklo_epi16(rg_high, be_high));
    _mm_storeu_si128(out + 3, _mm_unpackhi_epi16(rg_high, be_high));
  }
#endif
  for (; i < width; ++i) pixels[i] = {red[i], green[i], blue[i], exponent[i]};
}

class ScanlineDecoder {
 public:
  ScanlineDecoder(InputFile& input, std::span<Rgbe> pixels, std::int64_t index, std::int64_t count)
      : input_(input), pixels_(pixels), index_(index), count_(count) {}

  void decode() {
    const auto width = static_cast<std::int64_t>(pixels_.size());
    if (width == 0) return;
    if (width < min_rle_width || width > max_rle_width) return decode_old(0);
    // Radiance's freadcolrs: a line is new RLE only if it starts 2, 2 and a
    // length below 32768; otherwise those bytes are its first flat pixel.
    Rgbe& first = pixels_[0];
    first.r = next_byte();
    if (first.r != 2) {
      first.g = next_byte();
      first.b = next_byte();
      first.e = next_byte();
      if (first.r == 1 && first.g == 1 && first.b == 1) marker_at_line_start();
      return decode_old(1);
    }
    first.g = next_byte();
    first.b = next_byte();
    first.e = next_byte();
    if (first.g != 2 || (first.b & 0x80) != 0) return decode_old(1);
    const int stated = first.b << 8 | first.e;
    if (stated != width)
      fail("scanline length mismatch: " + where() + " says " + std::to_string(stated) + " pixels, the picture has " +
           std::to_string(width));
    decode_new();
  }

 private:
  std::uint8_t next_byte() {
    const int byte = input_.get();
    if (byte < 0) fail("truncated: " + where() + " ends early");
    return static_cast<std::uint8_t>(byte);
  }

  std::string where() const {
    if (count_ <= 0) return "a scanline";
    return "scanline " + std::to_string(index_ + 1) + " of " + std::to_string(count_);
  }

  [[noreturn]] void fail(const std::string& message) const { throw CorruptInput(input_.name(), message); }

  [[noreturn]] void run_past_end() const { fail("RLE run past the end of a line (" + where() + ")"); }

  [[noreturn]] void marker_at_line_start() const {
    fail("old-RLE run marker with no pixel before it at the start of " + where());
  }

  // Runs and literals per component, each component of the line in turn.
  // From the buffered bytes when the whole line is there (nearly always),
  // else byte by byte.
  void decode_new() {
    if (decode_new_buffered()) return;
    decode_new_bytewise();
  }

  // The worst line spends 2 bytes per pixel and component (runs of 1).
  // Each component is decoded into a plane of its own, where runs and
  // literals are memset and memcpy rather than byte stores four bytes
  // apart, then the planes are interleaved into pixels.
  bool decode_new_buffered() {
    const std::size_t width = pixels_.size();
    const std::span<const unsigned char> bytes = input_.peek(8 * width);
    const unsigned char* in = bytes.data();
    const unsigned char* const end = in + bytes.size();
    thread_local std::vector<std::uint8_t> planes;
    if (planes.size() < 4 * width) planes.resize(4 * width);
    for (std::size_t component = 0; component < 4; ++component) {
      std::uint8_t* out = planes.data() + component * width;
      for (std::size_t done = 0; done < width;) {
        if (in == end) return false;
        const std::uint8_t code = *in++;
        if (code > 128) {
          const std::size_t run = code & 127u;
          if (done + run > width) run_past_end();
          if (in == end) return false;
          std::memset(out + done, *in++, run);
          done += run;
        } else {
          const std::size_t run = code;
          if (done + run > width) run_past_end();
          if (static_cast<std::size_t>(end - in) < run) return false;
          std::memcpy(out + done, in, run);
          in += run;
          done += run;
        }
      }
    }
    interleave_planes(planes.data(), width, pixels_.data());
    input_.skip(static_cast<std::size_t>(in - bytes.data()));
    return true;
  }

  void decode_new_bytewise() {
    const std::size_t width = pixels_.size();
    auto* bytes = reinterpret_cast<std::uint8_t*>(pixels_.data());
    std::uint8_t literal[128];
    for (std::size_t component = 0; component < 4; ++component) {
      std::uint8_t* out = bytes + component;
      for (std::size_t done = 0; done < width;) {
        const std::uint8_t code = next_byte();
        if (code > 128) {
          const std::size_t run = code & 127u;
          if (done + run > width) run_past_end();
          const std::uint8_t value = next_byte();
          for (std::size_t k = 0; k < run; ++k) out[4 * (done + k)] = value;
          done += run;
        } else {
          const std::size_t run = code;
          if (done + run > width) run_past_end();
          if (input_.read(literal, run) != run) fail("truncated: " + where() + " ends early");
          for (std::size_t k = 0; k < run; ++k) out[4 * (done + k)] = literal[k];
          done += run;
        }
      }
    }
  }

  // Flat pixels, with 1,1,1,n markers repeating the pixel before them
  // n << shift times; shift grows by 8 while markers follow one another.
  // A marker at the very start of a line would repeat a pixel of another
  // line (Radiance reads before its buffer there); no real file does it,
  // so it is an error.
  void decode_old(std::size_t filled) {
    const std::size_t width = pixels_.size();
    unsigned shift = 0;
    while (filled < width) {
      Rgbe pixel;
      pixel.r = next_byte();
      pixel.g = next_byte();
      pixel.b = next_byte();
      pixel.e = next_byte();
      if (pixel.r == 1 && pixel.g == 1 && pixel.b == 1) {
        if (filled == 0) marker_at_line_start();
        const std::uint64_t run = std::uint64_t{pixel.e} << shift;
        if (run > width - filled) run_past_end();
        std::fill_n(pixels_.begin() + static_cast<std::ptrdiff_t>(filled), run, pixels_[filled - 1]);
        filled += static_cast<std::size_t>(run);
        // Capped so that the shift stays defined; a non-empty run that far
        // exceeds any line anyway.
        shift = std::min(shift + 8, 40u);
      } else {
        pixels_[filled++] = pixel;
        shift = 0;
      }
    }
  }

  InputFile& input_;
  std::span<Rgbe> pixels_;
  std::int64_t index_;
  std::int64_t count_;
};

}  // namespace

void decode_scanline(InputFile& input, std::span<Rgbe> pixels, std::int64_t index, std::int64_t count) {
  ScanlineDecoder(input, pixels, index, count).decode();
}

}  // namespace detail

namespace {

// Radiance's MINRUN: shorter repeats cost less as literals.
constexpr std::size_t min_run = 4;

void encode_new_component(const std::uint8_t* bytes, std::size_t width, std::vector<std::uint8_t>& out) {
  auto at = [bytes](std::size_t i) { return bytes[4 * i]; };
  std::size_t position = 0;
  while (position < width) {
    // Find the next run of at least min_run equal bytes (at most 127).
    std::size_t run_start = position;
    std::size_t run_length = 0;
    while (run_start < width) {
      run_length = 1;
      while (run_length < 127 && run_start + run_length < width && at(run_start + run_length) == at(run_start))
        ++run_length;
      if (run_length >= min_run) break;
      run_start += run_length;
    }
    if (run_start >= width) run_length = 0;
    // Two or three equal bytes before the run are cheaper as a short run.
    const std::size_t stretch = run_start - position;
    if (stretch > 1 && stretch < min_run && at(position + 1) == at(position) && at(run_start - 1) == at(position)) {
      out.push_back(static_cast<std::uint8_t>(128 + stretch));
      out.push_back(at(position));
      position = run_start;
    }
    // Literals up to the run, 128 at most per code.
    while (position < run_start) {
      const std::size_t chunk = std::min<std::size_t>(run_start - position, 128);
      out.push_back(static_cast<std::uint8_t>(chunk));
      for (std::size_t k = 0; k < chunk; ++k) out.push_back(at(position + k));
      position += chunk;
    }
    if (run_length >= min_run) {
      out.push_back(static_cast<std::uint8_t>(128 + run_length));
      out.push_back(at(run_start));
      position = run_start + run_length;
    }
  }
}

bool same_pixel(const Rgbe& a, const Rgbe& b) { return a.r == b.r && a.g == b.g && a.b == b.b && a.e == b.e; }

void push_pixel(const Rgbe& pixel, std::vector<std::uint8_t>& out) {
  out.insert(out.end(), {pixel.r, pixel.g, pixel.b, pixel.e});
}

// Old-style and flat lines store pixels as they are, so some pixels would
// read back as something else; encode_rgbe never makes them.
void check_storable(std::span<const Rgbe> pixels) {
  for (const Rgbe& pixel : pixels)
    if (pixel.r == 1 && pixel.g == 1 && pixel.b == 1)
      throw std::invalid_argument("a 1,1,1,n pixel would read back as an old-RLE run marker");
  const auto width = static_cast<std::int64_t>(pixels.size());
  if (width >= detail::min_rle_width && width <= detail::max_rle_width && pixels[0].r == 2 && pixels[0].g == 2 &&
      (pixels[0].b & 0x80) == 0)
    throw std::invalid_argument("a first pixel 2,2,n,m with n < 128 would read back as a new-RLE line start");
}

}  // namespace

void decode_rgbe(std::span<const Rgbe> pixels, std::span<float> rgb) {
  if (rgb.size() < 3 * pixels.size()) throw std::invalid_argument("decode_rgbe: the output needs 3 floats per pixel");
  if (simd::has_avx2()) return detail::decode_rgbe_avx2(pixels.data(), rgb.data(), pixels.size());
  float* out = rgb.data();
  for (const Rgbe& pixel : pixels) {
    detail::decode_pixel(pixel, out);
    out += 3;
  }
}

Rgbe encode_rgbe(float r, float g, float b) {
  // NaN fails every comparison, so it becomes 0 like a negative value.
  auto positive = [](float value) { return value > 0.0f ? static_cast<double>(value) : 0.0; };
  const double red = positive(r), green = positive(g), blue = positive(b);
  const double largest = std::max({red, green, blue});
  if (largest <= 1e-32) return {};
  int exponent = 127;  // saturates infinity and anything beyond the largest exponent byte
  if (std::isfinite(largest)) {
    std::frexp(largest, &exponent);
    exponent = std::min(exponent, 127);
  }
  // Radiance's frexp(max) * 256 / max, exactly: a power of two, so that the
  // truncated mantissas stay below 256 except when saturating.
  const double scale = std::ldexp(1.0, 8 - exponent);
  auto mantissa = [scale](double value) { return static_cast<std::uint8_t>(std::min(value * scale, 255.0)); };
  return {mantissa(red), mantissa(green), mantissa(blue), static_cast<std::uint8_t>(exponent + 128)};
}

void encode_scanline(std::span<const Rgbe> pixels, ScanlineEncoding encoding, std::vector<std::uint8_t>& out) {
  const auto width = static_cast<std::int64_t>(pixels.size());
  switch (encoding) {
    case ScanlineEncoding::new_rle: {
      if (width < detail::min_rle_width || width > detail::max_rle_width)
        throw std::invalid_argument("new RLE needs a width of 8 to 32767, not " + std::to_string(width));
      out.insert(out.end(), {2, 2, static_cast<std::uint8_t>(width >> 8), static_cast<std::uint8_t>(width & 255)});
      const auto* bytes = reinterpret_cast<const std::uint8_t*>(pixels.data());
      for (std::size_t component = 0; component < 4; ++component)
        encode_new_component(bytes + component, pixels.size(), out);
      return;
    }
    case ScanlineEncoding::old_rle: {
      check_storable(pixels);
      for (std::size_t i = 0; i < pixels.size();) {
        push_pixel(pixels[i], out);
        std::size_t repeats = 0;
        while (i + 1 + repeats < pixels.size() && same_pixel(pixels[i], pixels[i + 1 + repeats])) ++repeats;
        i += 1 + repeats;
        // A single repeat costs the same as a marker; keep it literal.
        if (repeats == 1) {
          push_pixel(pixels[i - 1], out);
        } else {
          for (std::size_t rest = repeats; rest > 0; rest >>= 8)
            push_pixel({1, 1, 1, static_cast<std::uint8_t>(rest & 255)}, out);
        }
      }
      return;
    }
    case ScanlineEncoding::flat:
      check_storable(pixels);
      for (const Rgbe& pixel : pixels) push_pixel(pixel, out);
      return;
  }
  throw std::invalid_argument("unknown scanline encoding");
}

void decode_scanline(InputFile& input, std::span<Rgbe> pixels) { detail::decode_scanline(input, pixels, 0, 0); }

}  // namespace wardtone::radiance
