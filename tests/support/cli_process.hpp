#pragma once

// The CLI as a child process with its stderr captured, for the runs that must end at once
// (a refusal at start): one that has not ended within 5 s is killed.

#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <string>
#include <vector>

extern char** environ;

namespace auvplan::test {

/// The CLI's exit code, or -1 when it could not start, ended by a signal or was killed
/// after 5 s (a server that started when it should have refused).
inline int run_cli(std::vector<std::string> args, std::string* err = nullptr) {
  args.insert(args.begin(), AUVPLAN_CLI);
  int pipe_fd[2];
  if (::pipe(pipe_fd) != 0) return -1;
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, pipe_fd[1], 2);
  posix_spawn_file_actions_addclose(&fa, pipe_fd[0]);
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, AUVPLAN_CLI, &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  ::close(pipe_fd[1]);
  if (rc != 0) {
    ::close(pipe_fd[0]);
    return -1;
  }
  std::string text;
  char buffer[1024];
  int status = 0;
  bool ended = false;
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (!ended && std::chrono::steady_clock::now() < until) {
    pollfd p{pipe_fd[0], POLLIN, 0};
    if (::poll(&p, 1, 50) > 0) {
      const ssize_t k = ::read(pipe_fd[0], buffer, sizeof buffer);
      if (k > 0) text.append(buffer, static_cast<std::size_t>(k));
    }
    ended = ::waitpid(pid, &status, WNOHANG) == pid;
  }
  if (!ended) {
    ::kill(pid, SIGKILL);
    ::waitpid(pid, &status, 0);
  }
  for (ssize_t k; ended && (k = ::read(pipe_fd[0], buffer, sizeof buffer)) > 0;)
    text.append(buffer, static_cast<std::size_t>(k));
  ::close(pipe_fd[0]);
  if (err != nullptr) *err = text;
  return ended && WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace auvplan::test
