#pragma once
// Runs the built `auvplan` binary with arguments and captures exit code, stdout, stderr.

#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace auvplan::testing {

struct CliResult {
  int exit_code = -1;
  std::string out;
  std::string err;
  /// Lines on stderr (a trailing newline does not start another line).
  std::size_t err_lines() const {
    std::size_t n = 0;
    for (const char c : err) n += c == '\n' ? 1 : 0;
    return n + (!err.empty() && err.back() != '\n' ? 1 : 0);
  }
};

/// A fresh empty directory, removed with the object.
class TempDir {
 public:
  TempDir() {
    static std::atomic<int> counter{0};
    path_ = std::filesystem::temp_directory_path() /
            ("auvplan-test-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  /// Names of the entries in the directory.
  std::vector<std::string> entries() const {
    std::vector<std::string> out;
    for (const auto& e : std::filesystem::directory_iterator(path_)) {
      out.push_back(e.path().filename().string());
    }
    return out;
  }

 private:
  std::filesystem::path path_;
};

inline std::string shell_quote(const std::string& s) {
  std::string out(1, '\'');
  for (const char c : s) {
    if (c == '\'') {
      out.append("'\\''");
    } else {
      out.push_back(c);
    }
  }
  out.push_back('\'');
  return out;
}

inline std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// `shell_prefix`: shell commands run first in the same shell (say, a `ulimit`).
inline CliResult run_cli(const std::vector<std::string>& args,
                         const std::string& shell_prefix = "") {
  const TempDir capture;
  std::string command = shell_prefix + shell_quote(AUVPLAN_CLI);
  for (const auto& a : args) command.append(" ").append(shell_quote(a));
  command.append(" >").append(shell_quote(capture.file("out")));
  command.append(" 2>").append(shell_quote(capture.file("err")));
  command.append(" </dev/null");
  const int status = std::system(command.c_str());
  CliResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(capture.file("out"));
  r.err = slurp(capture.file("err"));
  return r;
}

}  // namespace auvplan::testing
