// SPDX-License-Identifier: MIT
#include <OpenEXR/Iex.h>

#include <cctype>
#include <new>
#include <string>

#include "formats/openexr/exr_detail.hpp"
#include "wardtone/core/errors.hpp"

namespace wardtone::openexr::detail {

InputStream::InputStream(InputFile& input) : Imf::IStream(input.name().c_str()), input_(input) {}

bool InputStream::read(char c[], int n) {
  if (n < 0) throw Iex::InputExc("negative read size");
  const auto wanted = static_cast<std::size_t>(n);
  std::size_t got = 0;
  try {
    got = input_.read(c, wanted);
  } catch (...) {
    failure_ = std::current_exception();
    throw Iex::IoExc("read failed");
  }
  if (got < wanted)
    throw Iex::InputExc("unexpected end of file: " + std::to_string(wanted) + " bytes wanted at offset " +
                        std::to_string(input_.position() - got) + ", " + std::to_string(got) + " there");
  // IStream's contract: false once the last byte has been read.
  return input_.position() < input_.size();
}

std::uint64_t InputStream::tellg() { return input_.position(); }

void InputStream::seekg(std::uint64_t position) {
  // InputFile stops at the end; the next read then reports the short file.
  try {
    input_.seek(position);
  } catch (...) {
    failure_ = std::current_exception();
    throw Iex::IoExc("seek failed");
  }
}

OutputStream::OutputStream(ByteSink& output) : Imf::OStream(output.name().c_str()), output_(output) {}

void OutputStream::write(const char c[], int n) {
  if (n < 0) throw Iex::ArgExc("negative write size");
  try {
    output_.write(c, static_cast<std::size_t>(n));
  } catch (...) {
    failure_ = std::current_exception();
    throw Iex::IoExc("write failed");
  }
}

std::uint64_t OutputStream::tellp() { return output_.tell(); }

void OutputStream::seekp(std::uint64_t position) {
  try {
    output_.seek(position);
  } catch (...) {
    failure_ = std::current_exception();
    throw Iex::IoExc("seek failed");
  }
}

std::string describe_box(std::int64_t x0, std::int64_t y0, std::int64_t x1, std::int64_t y1) {
  // Appended piece by piece: GCC 12 warns (-Wrestrict) on "(" + std::string.
  std::string text("(");
  text += std::to_string(x0);
  text += ',';
  text += std::to_string(y0);
  text += ")-(";
  text += std::to_string(x1);
  text += ',';
  text += std::to_string(y1);
  text += ')';
  return text;
}

std::string tidy_message(std::string_view message, const std::string& file_name) {
  std::string text(message);
  const std::string marker = "\"" + file_name + "\". ";
  if (const auto at = text.rfind(marker); at != std::string::npos) text.erase(0, at + marker.size());
  std::string line;
  for (char c : text) {
    const bool space = std::isspace(static_cast<unsigned char>(c)) != 0;
    if (space && (line.empty() || line.back() == ' ')) continue;
    line.push_back(space ? ' ' : c);
  }
  while (!line.empty() && line.back() == ' ') line.pop_back();
  constexpr std::size_t longest = 300;
  if (line.size() > longest) line = line.substr(0, longest) + "...";
  return line.empty() ? "unknown error" : line;
}

void rethrow_translated(const std::string& subject, std::string_view context, std::exception_ptr failure,
                        Direction direction) {
  if (failure) std::rethrow_exception(failure);
  const std::string prefix = std::string(context) + ": ";
  try {
    throw;
  } catch (const Error&) {
    throw;
  } catch (const std::bad_alloc&) {
    throw LimitExceeded(subject, prefix + "not enough memory");
  } catch (const std::exception& error) {
    if (direction == Direction::writing) throw IoError(subject, prefix + tidy_message(error.what(), subject));
    throw CorruptInput(subject, prefix + tidy_message(error.what(), subject));
  } catch (...) {
    if (direction == Direction::writing) throw IoError(subject, prefix + "unknown error");
    throw CorruptInput(subject, prefix + "unknown error");
  }
}

}  // namespace wardtone::openexr::detail
