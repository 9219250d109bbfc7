// SPDX-License-Identifier: MIT
#pragma once

#include <stdexcept>
#include <string>

namespace wardtone {

/// Every error names its subject (a file path, "-" for a standard stream, or an
/// option) so that the command line can print "wardtone: error: SUBJECT: what".
/// The kinds let callers tell a broken file from a missing library feature, and
/// let the command line choose its exit status.
class Error : public std::runtime_error {
 public:
  Error(std::string subject, const std::string& message)
      : std::runtime_error(message), subject_(std::move(subject)), message_(message) {
    compose();
  }
  /// "SUBJECT: message", or the message alone when there is no subject.
  const char* what() const noexcept override { return text_.c_str(); }
  /// The message without its subject.
  const std::string& message() const noexcept { return message_; }
  const std::string& subject() const noexcept { return subject_; }
  void set_subject(std::string subject) {
    subject_ = std::move(subject);
    compose();
  }

 private:
  void compose() { text_ = subject_.empty() ? message_ : subject_ + ": " + message_; }

  std::string subject_;
  std::string message_;
  std::string text_;
};

/// The file could not be opened, read or written.
class IoError : public Error {
  using Error::Error;
};

/// The file claims to be of a format but breaks its rules.
class CorruptInput : public Error {
  using Error::Error;
};

/// A valid file, or a request, that this program does not handle.
class Unsupported : public Error {
  using Error::Error;
};

/// A header or a setting asks for more than the program allows or the file holds.
class LimitExceeded : public Error {
  using Error::Error;
};

/// A setting that cannot apply to this picture (a region outside it, say).
class InvalidSetting : public Error {
  using Error::Error;
};

/// A request that cannot be right whatever the input holds (an output that
/// names the input, a format that cannot hold the depth asked for): the
/// command line's exit status 2.
class UsageError : public Error {
  using Error::Error;
};

}  // namespace wardtone
