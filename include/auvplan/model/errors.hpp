#pragma once
// The library's exception hierarchy. The library never prints; the CLI and the service map
// these types to exit codes / HTTP statuses (see docs/cli.md).

#include <stdexcept>
#include <string>

namespace auvplan {

/// Base of every exception auvplan throws on purpose.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// `text` with control characters (newlines in a user's id, say) escaped as \n, \t, \xNN,
/// so that an error message is always exactly one line on a terminal.
std::string one_line(const std::string& text);

/// The user's input is wrong: a file, a field, a value. CLI exit code 2, HTTP 400.
/// `where` is "<source>: <json path>" (either part may be empty).
class InputError : public Error {
 public:
  InputError(std::string source, std::string path, const std::string& problem);
  explicit InputError(const std::string& message) : Error(one_line(message)) {}

  const std::string& source() const noexcept { return source_; }
  const std::string& path() const noexcept { return path_; }

 private:
  std::string source_;
  std::string path_;
};

/// A file could not be read or written for reasons outside its content. CLI exit code 3.
class IoError : public Error {
 public:
  using Error::Error;
};

/// A bug: an invariant auvplan itself should have kept. CLI exit code 4.
class InternalError : public Error {
 public:
  using Error::Error;
};

}  // namespace auvplan
