#include "auvplan/service/access.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "auvplan/model/errors.hpp"

namespace auvplan::service {

namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

}  // namespace

std::vector<std::string> read_token_file(const std::string& path) {
  auto fail = [&](const std::string& problem) {
    throw InputError(fmt::format("--token-file \"{}\": {}", path, problem));
  };
  // Opened first and checked on the descriptor, so the mode checked is that of the file read.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOCTTY | O_NONBLOCK);
  if (fd < 0) fail(std::strerror(errno));
  struct stat st {};
  std::string text;
  bool ok = ::fstat(fd, &st) == 0;
  if (ok && S_ISREG(st.st_mode) && (st.st_mode & 077) == 0 && st.st_size <= (1 << 20)) {
    char buffer[4096];
    for (ssize_t n; (n = ::read(fd, buffer, sizeof buffer)) > 0;)
      text.append(buffer, static_cast<std::size_t>(n));
  }
  ::close(fd);
  if (!ok) fail(std::strerror(errno));
  if (!S_ISREG(st.st_mode)) fail("not a regular file");
  if ((st.st_mode & 077) != 0) {
    fail(fmt::format("readable or writable by others (mode {:04o}); run chmod 600 on it",
                     st.st_mode & 07777));
  }
  if (st.st_size > (1 << 20)) fail("larger than 1 MiB");
  std::vector<std::string> tokens;
  std::size_t start = 0;
  while (start <= text.size()) {
    const auto end = std::min(text.find('\n', start), text.size());
    const std::string line = trim(text.substr(start, end - start));
    if (!line.empty() && line[0] != '#') tokens.push_back(line);
    start = end + 1;
  }
  if (tokens.empty()) fail("holds no token (one a line; blank lines and # comments are ignored)");
  return tokens;
}

bool is_loopback_host(const std::string& host) {
  if (host == "localhost" || host == "::1") return true;
  in_addr a{};
  if (::inet_pton(AF_INET, host.c_str(), &a) != 1) return false;
  return (ntohl(a.s_addr) >> 24U) == 127U;
}

void check_exposure(const std::string& host, const std::vector<std::string>& tokens) {
  if (!tokens.empty() || is_loopback_host(host)) return;
  throw InputError(fmt::format(
      "refusing to listen on {} without access control (anyone who can reach it could read and "
      "change every mission): give --token-file FILE, or listen on 127.0.0.1",
      host));
}

bool token_matches(const std::string& presented, const std::vector<std::string>& tokens) {
  unsigned any = 0;
  for (const auto& t : tokens) {
    // Differences in length or in any byte accumulate; nothing returns early.
    unsigned diff = presented.size() == t.size() ? 0U : 1U;
    for (std::size_t k = 0; k < t.size(); ++k) {
      const char p = k < presented.size() ? presented[k] : '\0';
      diff |= static_cast<unsigned char>(p ^ t[k]);
    }
    any |= static_cast<unsigned>(diff == 0U);
  }
  return any != 0U;
}

}  // namespace auvplan::service
