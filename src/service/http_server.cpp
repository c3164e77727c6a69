// The service on a socket: every request goes to Service::handle; httplib's own errors
// (unknown method, body too large) get the same JSON error shape.
//
// cpp-httplib 0.11 (Debian's, compiled) reads a request through a per-request SocketStream
// whose timeout restarts on every byte, with no limit on the number or total size of the
// headers, a listen backlog of 5 and read-ahead bytes dropped between requests. Its
// connection loop is a virtual (process_and_close_socket, as its SSLServer overrides), so
// GuardedServer replaces only that loop: one GuardedStream per connection enforces the
// whole-request deadline, the head limits and a bound on the body's bytes on the wire, and
// keeps read-ahead bytes for the next (pipelined) request. Parsing stays httplib's. With
// --cert and --key the stream's bytes go through a TLS session of tls.hpp instead.

#include <fmt/format.h>
#include <httplib.h>
#include <netinet/tcp.h>
#include <poll.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <chrono>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>

#include "auvplan/model/errors.hpp"
#include "auvplan/service/access.hpp"
#include "auvplan/service/service.hpp"
#include "idle_connections.hpp"
#include "tls.hpp"

namespace auvplan::service {

namespace {

using Clock = std::chrono::steady_clock;

// Requests may carry any bytes in the method and path; nlohmann's dump() throws on invalid
// UTF-8 (uncaught in httplib's error handler it aborted the server), so they are replaced.
std::string error_body(const std::string& message) {
  return nlohmann::json{{"error", message}}.dump(-1, ' ', false,
                                                 nlohmann::json::error_handler_t::replace);
}

// The reason phrases of the replies written without httplib (its table is not exported).
const char* reason(int status) {
  switch (status) {
    case 408:
      return "Request Timeout";
    case 413:
      return "Payload Too Large";
    case 431:
      return "Request Header Fields Too Large";
    default:
      return "Service Unavailable";
  }
}

// Why a connection stopped reading a request.
enum class Cut { None, HeadBytes, HeadLines, Deadline, BodyBytes, Stopping };

int poll_one(int fd, short events, Clock::time_point until) {
  const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(until - Clock::now());
  pollfd p{fd, events, 0};
  const int r = ::poll(&p, 1, static_cast<int>(std::clamp<long long>(left.count(), 0, 100)));
  return r;
}

// One connection's bytes, read through a buffer kept across requests.
class GuardedStream final : public httplib::Stream {
 public:
  GuardedStream(int sock, const ServiceOptions& o, const std::atomic<bool>& stopping,
                TlsConnection* tls)
      : sock_(sock), o_(o), stopping_(stopping), tls_(tls) {}

  bool has_buffered() const { return pos_ < len_ || (tls_ != nullptr && tls_->pending()); }
  bool readable_now() const { return poll_one(sock_, POLLIN, {}) > 0; }
  void begin_request(Clock::time_point start) {
    deadline_ = start + seconds_of(o_.request_timeout);
    in_head_ = true;
    head_bytes_ = body_bytes_ = line_bytes_ = lines_ = 0;
    last_ = '\0';
    cut_ = Cut::None;
  }
  Cut cut() const { return cut_; }
  void close_after() { close_ = true; }
  bool must_close() const { return close_ || cut_ != Cut::None; }

  bool is_readable() const override { return has_buffered() || readable_now(); }
  bool is_writable() const override { return poll_one(sock_, POLLOUT, {}) >= 0; }

  ssize_t read(char* ptr, std::size_t size) override {
    if (cut_ != Cut::None) return -1;
    if (pos_ == len_) {
      const ssize_t got = fill();
      if (got <= 0) return got;
    }
    const std::size_t n = std::min(size, len_ - pos_);
    if (!account(buffer_ + pos_, n)) return -1;
    std::copy_n(buffer_ + pos_, n, ptr);
    pos_ += n;
    return static_cast<ssize_t>(n);
  }

  ssize_t write(const char* ptr, std::size_t size) override {
    // A client that does not read its reply holds the worker no longer than one deadline.
    const auto until = Clock::now() + seconds_of(o_.request_timeout);
    for (;;) {
      const int r = poll_one(sock_, POLLOUT, until);
      if (r < 0) return -1;
      if (r > 0) break;
      if (Clock::now() >= until) return -1;
    }
    if (tls_ != nullptr) return tls_->write(ptr, size, until);
    return ::send(sock_, ptr, size, MSG_NOSIGNAL);
  }

  void get_remote_ip_and_port(std::string& ip, int& port) const override {
    address(::getpeername, ip, port);
  }
  void get_local_ip_and_port(std::string& ip, int& port) const override {
    address(::getsockname, ip, port);
  }
  int socket() const override { return sock_; }

  static std::chrono::nanoseconds seconds_of(double s) {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>(s));
  }

 private:
  ssize_t fill() {
    short want = POLLIN;  // a TLS session may need to write before it can read
    for (;;) {
      if (stopping_) return stop(Cut::Stopping);
      if (Clock::now() >= deadline_) return stop(Cut::Deadline);
      if (tls_ == nullptr || !tls_->pending()) {
        const int r = poll_one(sock_, want, deadline_);
        if (r < 0 && errno != EINTR) return -1;
        if (r <= 0) continue;
      }
      const ssize_t got = tls_ != nullptr ? tls_->read(buffer_, sizeof buffer_, want)
                                          : ::recv(sock_, buffer_, sizeof buffer_, 0);
      if (got == TlsConnection::kAgain || (got < 0 && tls_ == nullptr && errno == EINTR)) continue;
      if (got > 0) {
        pos_ = 0;
        len_ = static_cast<std::size_t>(got);
      }
      return got;
    }
  }
  ssize_t stop(Cut why) {
    cut_ = why;
    return -1;
  }

  // The head ends at its first empty line; until then its bytes and lines are limited.
  // The body's bytes on the wire are bounded too: chunk framing (httplib buffers a chunk-size
  // line whole) and a body declared larger than the limit, which httplib reads to skip it.
  bool account(const char* p, std::size_t n) {
    std::size_t k = 0;
    while (k < n && in_head_) {
      const char c = p[k++];
      ++head_bytes_;
      ++line_bytes_;
      if (c == '\n') {
        // httplib ends the head at the first "\r\n" line after the request line.
        if (lines_ > 0 && line_bytes_ == 2 && last_ == '\r') {
          in_head_ = false;
        } else {
          ++lines_;
        }
        line_bytes_ = 0;
      }
      last_ = c;
      if (head_bytes_ > o_.max_header_bytes) cut_ = Cut::HeadBytes;
      if (lines_ > o_.max_headers + 1) cut_ = Cut::HeadLines;
      if (cut_ != Cut::None) return false;
    }
    body_bytes_ += n - k;
    if (body_bytes_ > 4 * o_.max_body + 65536) cut_ = Cut::BodyBytes;
    return cut_ == Cut::None;
  }

  template <typename F>
  void address(F get, std::string& ip, int& port) const {
    sockaddr_storage a{};
    socklen_t size = sizeof a;
    ip.clear();
    port = 0;
    if (get(sock_, reinterpret_cast<sockaddr*>(&a), &size) != 0) return;
    char text[INET6_ADDRSTRLEN] = {};
    if (a.ss_family == AF_INET) {
      const auto* v4 = reinterpret_cast<const sockaddr_in*>(&a);
      ::inet_ntop(AF_INET, &v4->sin_addr, text, sizeof text);
      port = ntohs(v4->sin_port);
    } else if (a.ss_family == AF_INET6) {
      const auto* v6 = reinterpret_cast<const sockaddr_in6*>(&a);
      ::inet_ntop(AF_INET6, &v6->sin6_addr, text, sizeof text);
      port = ntohs(v6->sin6_port);
    }
    ip = text;
  }

  int sock_;
  const ServiceOptions& o_;
  const std::atomic<bool>& stopping_;
  TlsConnection* tls_;  // nullptr: plain HTTP
  char buffer_[16384];  // a whole TLS record's plaintext
  std::size_t pos_ = 0, len_ = 0;
  Clock::time_point deadline_{};
  bool in_head_ = true, close_ = false;
  char last_ = '\0';
  std::size_t head_bytes_ = 0, body_bytes_ = 0, line_bytes_ = 0, lines_ = 0;
  Cut cut_ = Cut::None;
};

// The connection a worker thread serves: httplib's handlers run on that thread.
thread_local GuardedStream* current_stream = nullptr;

// The request target's query (after '?'), which httplib splits into params but Service
// takes as it came.
std::string query_of(const httplib::Request& req) {
  const std::size_t q = req.target.find('?');
  return q == std::string::npos ? "" : req.target.substr(q + 1);
}

void close_connection(httplib::Response& res) {
  res.set_header("Connection", "close");
  if (current_stream != nullptr) current_stream->close_after();
}

void set_error(httplib::Response& res, int status, const std::string& message) {
  res.status = status;
  res.set_content(error_body(message), "application/json");
}

// httplib's pool, stopping the hand-offs from the idle connections first: the accept loop
// deletes its pool when it ends, also on an accept() error, without a stop().
class Pool final : public httplib::TaskQueue {
 public:
  Pool(std::size_t n, std::function<void()> before_shutdown)
      : pool_(n), before_shutdown_(std::move(before_shutdown)) {}
  void enqueue(std::function<void()> fn) override { pool_.enqueue(std::move(fn)); }
  void shutdown() override {
    before_shutdown_();
    pool_.shutdown();
  }

 private:
  httplib::ThreadPool pool_;
  std::function<void()> before_shutdown_;
};

class GuardedServer final : public httplib::Server {
 public:
  explicit GuardedServer(const ServiceOptions& o)
      : o_(o),
        tls_(o.tls != nullptr ? std::make_unique<TlsConnections>(o.tls) : nullptr),
        idle_([this](int fd) { resume(fd); }, o.max_idle_connections) {
    new_task_queue = [this] {
      pool_ = new Pool(static_cast<size_t>(o_.workers), [this] { request_stop(); });
      return pool_;
    };
  }
  ~GuardedServer() override { request_stop(); }
  GuardedServer(const GuardedServer&) = delete;
  GuardedServer& operator=(const GuardedServer&) = delete;

  // Before httplib's stop(): the pool lives until its accept loop ends, so the idle
  // connections stop handing sockets to it first.
  void request_stop() {
    stopping_ = true;
    idle_.stop();
  }
  // httplib listens with a backlog of 5; a second listen() on the bound socket resizes it.
  bool resize_backlog() { return ::listen(svr_sock_, o_.backlog) == 0; }

 private:
  bool process_and_close_socket(socket_t sock) override {
    int yes = 1;
    ::setsockopt(sock, IPPROTO_TCP, TCP_NODELAY, &yes, sizeof yes);
    if (tls_ != nullptr) tls_->accept(sock);  // serve() closes a socket it made no session for
    serve(sock);
    return true;
  }
  void resume(int fd) {
    pool_->enqueue([this, fd] { serve(fd); });
  }

  // Serves the requests a connection has ready; one with none pending waits among the idle
  // connections, not on this worker. Read-ahead bytes (pipelined requests) stay here.
  void serve(int sock) {
    TlsConnection* tls = tls_ != nullptr ? tls_->find(sock) : nullptr;
    GuardedStream strm(sock, o_, stopping_, tls);
    current_stream = &strm;
    bool idle = false;
    std::optional<Clock::time_point> handshake;
    while (!stopping_ && (tls_ == nullptr || tls != nullptr)) {
      if (!strm.has_buffered() && !strm.readable_now()) {
        idle = true;
        break;
      }
      if (tls != nullptr && !tls->established()) {
        // From its first byte the handshake counts against the first request's deadline.
        handshake = Clock::now();
        const auto until = *handshake + GuardedStream::seconds_of(o_.request_timeout);
        if (!tls->handshake(until, stopping_)) break;
        continue;
      }
      strm.begin_request(handshake.value_or(Clock::now()));
      handshake.reset();
      bool closed = false;
      const bool ok = process_request(strm, false, closed, nullptr);
      // A request line cut short is dropped by httplib without a reply: answer it here.
      if (!ok && strm.cut() != Cut::None) reply_cut(strm);
      if (!ok || closed || strm.must_close()) break;
    }
    current_stream = nullptr;
    if (idle) return idle_.add(sock, Clock::now() + GuardedStream::seconds_of(o_.idle_timeout));
    if (tls_ != nullptr) tls_->close(sock);
    ::shutdown(sock, SHUT_RDWR);
    ::close(sock);
  }

  void reply_cut(GuardedStream& strm) const {
    httplib::Response res;
    describe_cut(strm.cut(), res);
    const std::string text = fmt::format(
        "HTTP/1.1 {} {}\r\nContent-Type: application/json\r\nContent-Length: {}\r\n"
        "Connection: close\r\n\r\n{}",
        res.status, reason(res.status), res.body.size(), res.body);
    (void)strm.write(text.data(), text.size());
  }

 public:
  void describe_cut(Cut cut, httplib::Response& res) const {
    switch (cut) {
      case Cut::HeadBytes:
        return set_error(res, 431,
                         fmt::format("request line and headers larger than the limit of {} "
                                     "bytes (--max-header-bytes)",
                                     o_.max_header_bytes));
      case Cut::HeadLines:
        return set_error(res, 431,
                         fmt::format("more than {} header lines (--max-headers)", o_.max_headers));
      case Cut::Deadline:
        return set_error(res, 408,
                         fmt::format("request not received within {} s (--request-timeout)",
                                     o_.request_timeout));
      case Cut::BodyBytes:
        return set_error(
            res, 413, fmt::format("request body larger than the limit of {} bytes", o_.max_body));
      case Cut::Stopping:
        return set_error(res, 503, "the server is shutting down");
      case Cut::None:
        return;
    }
  }

 private:
  const ServiceOptions& o_;
  std::atomic<bool> stopping_{false};
  Pool* pool_ = nullptr;                 // owned by httplib's accept loop
  std::unique_ptr<TlsConnections> tls_;  // nullptr: plain HTTP; outlives idle_'s thread
  IdleConnections idle_;
};

std::string lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool has_body(const httplib::Request& req) {
  return req.has_header("Transfer-Encoding") ||
         (req.has_header("Content-Length") && req.get_header_value("Content-Length") != "0");
}

// Checks made on the head alone, before any body byte is read: access, framing, media type.
// Returns 0 when the request may go on, else the status already set in res.
int precheck(const ServiceOptions& o, const httplib::Request& req, httplib::Response& res) {
  const bool health = req.path == "/health" && (req.method == "GET" || req.method == "HEAD");
  if (!o.tokens.empty() && !health) {
    const std::string auth = req.get_header_value("Authorization");
    const bool bearer = auth.size() > 7 && lower(auth.substr(0, 7)) == "bearer ";
    if (!bearer || !token_matches(auth.substr(7), o.tokens)) {
      set_error(res, 401,
                bearer ? "invalid bearer token"
                       : "authentication required: send Authorization: Bearer <token>");
      res.set_header("WWW-Authenticate", bearer ? R"(Bearer error="invalid_token")" : "Bearer");
      return 401;
    }
  }
  if (req.has_header("Content-Length")) {
    const std::string length = req.get_header_value("Content-Length");
    if (length.empty() || length.find_first_not_of("0123456789") != std::string::npos ||
        req.get_header_value_count("Content-Length") != 1) {
      set_error(res, 400, "Content-Length must be one decimal number");
      return 400;
    }
    // Refused before reading, not after httplib has read the declared bytes to skip them.
    if (length.size() > 19 || std::stoull(length) > o.max_body) {
      set_error(res, 413,
                fmt::format("request body larger than the limit of {} bytes", o.max_body));
      return 413;
    }
  }
  if (req.has_header("Transfer-Encoding")) {
    // Anything but plain chunked would be read to the end of the connection; both framings
    // at once is how requests are smuggled past proxies.
    if (lower(req.get_header_value("Transfer-Encoding")) != "chunked" ||
        req.has_header("Content-Length")) {
      set_error(res, 400, "Transfer-Encoding must be \"chunked\" alone (without Content-Length)");
      return 400;
    }
  }
  if (has_body(req)) {
    std::string type = req.get_header_value("Content-Type");
    type = lower(type.substr(0, type.find(';')));
    type.erase(0, type.find_first_not_of(" \t"));
    type.erase(type.find_last_not_of(" \t") + 1);
    if (type != "application/json") {
      set_error(res, 415,
                fmt::format("Content-Type must be application/json, got \"{}\"",
                            req.get_header_value("Content-Type")));
      return 415;
    }
  }
  return 0;
}

void respond(const Response& r, httplib::Response& res) {
  res.status = r.status;
  if (!r.allow.empty()) res.set_header("Allow", r.allow);
  if (r.status != 204) res.set_content(r.body, "application/json");
}

}  // namespace

struct HttpServer::Impl {
  explicit Impl(Service& s) : service(s), server(s.options()) {}
  Service& service;
  GuardedServer server;
};

HttpServer::HttpServer(Service& service) : impl_(std::make_unique<Impl>(service)) {
  const ServiceOptions& o = service.options();
  check_exposure(o.host, o.tokens);
  auto& svr = impl_->server;
  svr.set_payload_max_length(o.max_body);
  svr.set_tcp_nodelay(true);
  svr.set_read_timeout(1, 0);  // recv() runs only after poll() said there are bytes
  // What the Keep-Alive header advertises: no longer than the idle timeout really is.
  svr.set_keep_alive_timeout(std::max<time_t>(1, static_cast<time_t>(o.idle_timeout)));
  svr.set_keep_alive_max_count(1000);
  // httplib sets SO_REUSEPORT, which let a second `serve` share the port (and the clients)
  // with its own cached live states; SO_REUSEADDR alone still allows a quick restart.
  svr.set_socket_options([](socket_t sock) {
    int yes = 1;
    setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, reinterpret_cast<void*>(&yes), sizeof(yes));
    setsockopt(sock, IPPROTO_TCP, TCP_NODELAY, reinterpret_cast<void*>(&yes), sizeof(yes));
  });
  svr.set_pre_routing_handler([&o, &service](const httplib::Request& req, httplib::Response& res) {
    if (precheck(o, req, res) != 0) {
      if (has_body(req)) close_connection(res);  // its body was not read
      return httplib::Server::HandlerResponse::Handled;
    }
    // Without Content-Length or Transfer-Encoding a request has no body (RFC 9112 6.3);
    // httplib would read one until the client closed the connection.
    const bool takes_body = req.method == "POST" || req.method == "PUT" || req.method == "PATCH" ||
                            req.method == "DELETE";
    if (takes_body && !req.has_header("Content-Length") && !req.has_header("Transfer-Encoding")) {
      respond(service.handle(req.method, req.path, "", query_of(req)), res);
      return httplib::Server::HandlerResponse::Handled;
    }
    return httplib::Server::HandlerResponse::Unhandled;
  });
  svr.set_expect_100_continue_handler([&o](const httplib::Request& req, httplib::Response& res) {
    const int status = precheck(o, req, res);
    if (status != 0) close_connection(res);
    return status != 0 ? status : 100;
  });
  const auto handler = [&service](const httplib::Request& req, httplib::Response& res) {
    respond(service.handle(req.method, req.path, req.body, query_of(req)), res);
  };
  // Bodies arrive through a receiver that counts the decoded bytes (after chunking and any
  // Content-Encoding), so the limit holds for every transfer coding, not only Content-Length.
  const std::size_t max_body = o.max_body;
  const auto with_body = [&service, max_body](const httplib::Request& req, httplib::Response& res,
                                              const httplib::ContentReader& reader) {
    std::string body;
    bool over = false;
    const bool read = reader([&](const char* data, std::size_t n) {
      if (n > max_body - body.size()) {
        over = true;
        return false;
      }
      body.append(data, n);
      return true;
    });
    if (over) {
      close_connection(res);
      return set_error(res, 413,
                       fmt::format("request body larger than the limit of {} bytes", max_body));
    }
    if (!read) {
      close_connection(res);
      if (res.status == -1 || res.status < 400) res.status = 400;
      return;  // the error handler says why
    }
    respond(service.handle(req.method, req.path, body, query_of(req)), res);
  };
  svr.Get(".*", handler);
  svr.Options(".*", handler);
  svr.Post(".*", with_body);
  svr.Put(".*", with_body);
  svr.Delete(".*", with_body);
  svr.Patch(".*", with_body);
  svr.set_error_handler([&svr, max_body](const httplib::Request& req, httplib::Response& res) {
    if (current_stream != nullptr && current_stream->cut() != Cut::None) {
      svr.describe_cut(current_stream->cut(), res);
      res.set_header("Connection", "close");
      return;
    }
    if (!res.body.empty()) return;
    // httplib's own refusals (a malformed head, a URI too long, a declared body too large):
    // what follows on the connection cannot be trusted to start a request.
    close_connection(res);
    std::string message = fmt::format("HTTP {} for {} {}", res.status, req.method, req.path);
    if (res.status == 413) {
      message = fmt::format("request body larger than the limit of {} bytes", max_body);
    } else if (res.status == 400 && req.method.empty()) {
      message = "malformed request line or headers";
    }
    res.set_content(error_body(message), "application/json");
  });
  // httplib adds "Content-Length: 0" to every empty reply; a 204 must carry none (RFC 9110).
  svr.set_post_routing_handler([](const httplib::Request&, httplib::Response& res) {
    if (res.status == 204) res.headers.erase("Content-Length");
  });
  svr.set_exception_handler(
      [](const httplib::Request&, httplib::Response& res, std::exception_ptr ep) {
        std::string message = "internal error";
        try {
          std::rethrow_exception(ep);
        } catch (const std::exception& e) {
          message += std::string(": ") + e.what();
        } catch (...) {
        }
        res.status = 500;
        res.set_content(error_body(message), "application/json");
      });
}

HttpServer::~HttpServer() = default;

int HttpServer::bind() {
  const auto& o = impl_->service.options();
  int port = o.port;
  if (port == 0) {
    port = impl_->server.bind_to_any_port(o.host);
  } else if (!impl_->server.bind_to_port(o.host, port)) {
    port = -1;
  }
  if (port <= 0) throw IoError(fmt::format("cannot listen on {}:{}", o.host, o.port));
  if (!impl_->server.resize_backlog()) {
    throw IoError(fmt::format("cannot set the listen backlog on {}:{}", o.host, port));
  }
  return port;
}

void HttpServer::run() { impl_->server.listen_after_bind(); }

void HttpServer::stop() {
  impl_->server.request_stop();
  impl_->server.stop();
}

void HttpServer::wait_until_ready() const {
  while (!impl_->server.is_running()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
}

}  // namespace auvplan::service
