// SPDX-License-Identifier: MIT
#pragma once

#include <stdexcept>
#include <string>

namespace wardtone {

// Every error names its subject (a file path, "-" for a standard stream, or an
// option) so that the command line can print "wardtone: error: SUBJECT: what".
// The kinds let callers tell a broken file from a missing library feature, and
// let the command line choose its exit status.
class Error : public std::runtime_error {
 public:
  Error(std::string subject, const std::string& what)
      : std::runtime_error(what), subject_(std::move(subject)) {}
  const std::string& subject() const noexcept { return subject_; }
  void set_subject(std::string subject) { subject_ = std::move(subject); }

 private:
  std::string subject_;
};

// The file could not be opened, read or written.
class IoError : public Error {
  using Error::Error;
};

// The file claims to be of a format but breaks its rules.
class CorruptInput : public Error {
  using Error::Error;
};

// A valid file, or a request, that this program does not handle.
class Unsupported : public Error {
  using Error::Error;
};

// A header or a setting asks for more than the program allows or the file holds.
class LimitExceeded : public Error {
  using Error::Error;
};

// A setting that cannot apply to this picture (a region outside it, say).
class InvalidSetting : public Error {
  using Error::Error;
};

}  // namespace wardtone
