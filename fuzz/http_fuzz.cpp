// Raw request bytes through the HTTP server: a real HttpServer on 127.0.0.1 (port 0) runs
// in this process on the service of service_scratch.hpp; each input is written on a new
// connection, which is then shut for writing, and the replies are read to the end of the
// connection. A reply with status 500, or no end of the connection within kReplySeconds,
// aborts: libFuzzer keeps the input. The seeds
// (scripts/fuzz.sh) are whole requests: missions, events and plan requests with
// Content-Length or chunked bodies, pipelined pairs, HEAD and OPTIONS.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <thread>

#include "service_scratch.hpp"

namespace {
using Clock = std::chrono::steady_clock;
// Far beyond the server's 2 s request deadline: a server that keeps a connection open this
// long is hung. Wall time, so it is generous: at nice 19 on a loaded machine a plan request
// that takes 0.1 s of CPU was seen to take over 8 s to answer.
constexpr int kReplySeconds = 60;

[[noreturn]] void die(const std::string& what) {
  std::fprintf(stderr, "http fuzz: %s\n", what.c_str());
  std::abort();
}

class Server {
 public:
  ~Server() { stop(); }
  // The port of a server on `service`, started when the service is new.
  int on(auvplan::service::Service& service, bool fresh) {
    if (fresh || !http_) {
      stop();
      http_ = std::make_unique<auvplan::service::HttpServer>(service);
      port_ = http_->bind();
      thread_ = std::thread([this] { http_->run(); });
      http_->wait_until_ready();
    }
    return port_;
  }
  void stop() {
    if (!http_) return;
    http_->stop();
    thread_.join();
    http_.reset();
  }

 private:
  std::unique_ptr<auvplan::service::HttpServer> http_;
  std::thread thread_;
  int port_ = 0;
};

int connect_to(int port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) die("socket");
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) die("connect");
  return fd;
}

// Everything the server sends until it closes the connection.
std::string exchange(int port, const std::uint8_t* data, std::size_t size) {
  const int fd = connect_to(port);
  const auto until = Clock::now() + std::chrono::seconds(kReplySeconds);
  std::size_t sent = 0;
  while (sent < size) {
    pollfd p{fd, POLLOUT, 0};
    if (::poll(&p, 1, 100) <= 0) {
      if (Clock::now() > until)
        die("the server read nothing for " + std::to_string(kReplySeconds) + " s");
      continue;
    }
    const ssize_t n = ::send(fd, data + sent, size - sent, MSG_NOSIGNAL);
    if (n <= 0) break;  // the server closed early (a limit): its reply is still read
    sent += static_cast<std::size_t>(n);
  }
  ::shutdown(fd, SHUT_WR);
  std::string reply;
  char buf[4096];
  for (;;) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 100) <= 0) {
      if (Clock::now() > until) {
        die("no end of the reply within " + std::to_string(kReplySeconds) +
            " s; got: " + reply.substr(0, 500));
      }
      continue;
    }
    const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
    if (n <= 0) break;
    reply.append(buf, static_cast<std::size_t>(n));
  }
  ::close(fd);
  return reply;
}

// The status of each reply that can be framed (status line, headers, Content-Length);
// stops at the first that cannot (a HEAD reply's missing body shifts the rest).
void check_replies(const std::string& r) {
  std::size_t pos = 0;
  while (pos < r.size()) {
    if (r.compare(pos, 9, "HTTP/1.1 ") != 0 || pos + 12 > r.size()) return;
    const int status = std::atoi(r.substr(pos + 9, 3).c_str());
    if (status == 500) die("status 500: " + r.substr(pos, 2000));
    const std::size_t head_end = r.find("\r\n\r\n", pos);
    if (head_end == std::string::npos) return;
    std::size_t length = 0;
    const std::size_t cl = r.find("Content-Length: ", pos);
    if (cl != std::string::npos && cl < head_end) {
      length = std::strtoul(r.c_str() + cl + 16, nullptr, 10);
    }
    pos = head_end + 4 + length;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const bool no_sigpipe = std::signal(SIGPIPE, SIG_IGN) != SIG_ERR;
  (void)no_sigpipe;
  // The server is declared after the scratch so that it stops before the service goes.
  static auvplan::fuzz::ServiceScratch scratch("http");
  static Server server;
  auvplan::service::Service& service = scratch.next([] { server.stop(); });
  const int port = server.on(service, scratch.fresh());
  check_replies(exchange(port, data, size));
  return 0;
}
