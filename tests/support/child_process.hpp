#pragma once

// Runs part of a test in a forked child: for what must not touch the test process (memory
// limits, giving up root, a crash the test expects) and whose outcome comes back as text.

#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <exception>
#include <functional>
#include <string>

namespace auvplan::test {

struct ChildResult {
  bool exited = false;  ///< ended through _exit, not a signal
  int exit_code = -1;   ///< when exited
  int signal = 0;       ///< the signal that ended it, else 0
  std::string output;   ///< what the body returned
};

/// Forks, runs body in the child and hands its returned text back through a pipe. The child
/// exits 0 after the body returns, 1 if the body throws; it never returns into the test.
inline ChildResult run_in_child(const std::function<std::string()>& body) {
  ChildResult result;
  int pipe_fd[2];
  if (::pipe(pipe_fd) != 0) return result;
  const pid_t child = ::fork();
  if (child < 0) {
    ::close(pipe_fd[0]);
    ::close(pipe_fd[1]);
    return result;
  }
  if (child == 0) {
    ::close(pipe_fd[0]);
    int code = 0;
    std::string out;
    try {
      out = body();
    } catch (const std::exception& e) {
      out = e.what();
      code = 1;
    } catch (...) {
      code = 1;
    }
    for (std::size_t done = 0; done < out.size();) {
      const ssize_t k = ::write(pipe_fd[1], out.data() + done, out.size() - done);
      if (k <= 0) break;
      done += static_cast<std::size_t>(k);
    }
    ::_exit(code);
  }
  ::close(pipe_fd[1]);
  char buffer[4096];
  for (ssize_t k; (k = ::read(pipe_fd[0], buffer, sizeof buffer)) > 0;)
    result.output.append(buffer, static_cast<std::size_t>(k));
  ::close(pipe_fd[0]);
  int status = 0;
  ::waitpid(child, &status, 0);
  result.exited = WIFEXITED(status);
  if (result.exited) result.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) result.signal = WTERMSIG(status);
  return result;
}

}  // namespace auvplan::test
