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

/// An InputError about a planner option: the planner's name (`key` empty: no such planner)
/// or one of its parameters. what() names them as the CLI does (`--planner`,
/// `--param KEY (planner NAME)`); the parts are kept so that a front end with other field
/// names (the service: `$.planner`, `$.params.KEY`) can name its own.
class PlannerOptionError : public InputError {
 public:
  PlannerOptionError(std::string planner, std::string key, std::string problem);

  const std::string& planner() const noexcept { return planner_; }
  const std::string& key() const noexcept { return key_; }  ///< empty: the planner's name
  const std::string& problem() const noexcept { return problem_; }

 private:
  std::string planner_;
  std::string key_;
  std::string problem_;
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
