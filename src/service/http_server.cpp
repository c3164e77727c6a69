// The service on a socket: every request goes to Service::handle; httplib's own errors
// (unknown method, body too large) get the same JSON error shape.

#include <fmt/format.h>
#include <httplib.h>

#include <nlohmann/json.hpp>

#include "auvplan/model/errors.hpp"
#include "auvplan/service/service.hpp"

namespace auvplan::service {

namespace {

// Requests may carry any bytes in the method and path; nlohmann's dump() throws on invalid
// UTF-8 (uncaught in httplib's error handler it aborted the server), so they are replaced.
std::string error_body(const std::string& message) {
  return nlohmann::json{{"error", message}}.dump(-1, ' ', false,
                                                 nlohmann::json::error_handler_t::replace);
}

}  // namespace

struct HttpServer::Impl {
  explicit Impl(Service& s) : service(s) {}
  Service& service;
  httplib::Server server;
};

HttpServer::HttpServer(Service& service) : impl_(std::make_unique<Impl>(service)) {
  auto& svr = impl_->server;
  svr.set_payload_max_length(service.options().max_body);
  // A client that stalls mid-request holds a worker thread: 5 s, not httplib's 30 s.
  svr.set_read_timeout(5, 0);
  svr.set_write_timeout(30, 0);
  // httplib sets SO_REUSEPORT, which let a second `serve` share the port (and the clients)
  // with its own cached live states; SO_REUSEADDR alone still allows a quick restart.
  svr.set_socket_options([](socket_t sock) {
    int yes = 1;
    setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, reinterpret_cast<void*>(&yes), sizeof(yes));
  });
  const auto handler = [&service](const httplib::Request& req, httplib::Response& res) {
    const Response r = service.handle(req.method, req.path, req.body);
    res.status = r.status;
    res.set_content(r.body, "application/json");
  };
  svr.Get(".*", handler);
  svr.Post(".*", handler);
  svr.Put(".*", handler);
  svr.Delete(".*", handler);
  svr.Patch(".*", handler);
  const std::size_t max_body = service.options().max_body;
  svr.set_error_handler([max_body](const httplib::Request& req, httplib::Response& res) {
    if (!res.body.empty()) return;
    std::string message = fmt::format("HTTP {} for {} {}", res.status, req.method, req.path);
    if (res.status == 413) {
      // httplib also refuses form-encoded bodies above 8 KiB (curl -d's default type).
      message = req.get_header_value("Content-Type") == "application/x-www-form-urlencoded"
                    ? "request body too large for Content-Type application/x-www-form-urlencoded "
                      "(8192 bytes); send it as application/json"
                    : fmt::format("request body larger than the limit of {} bytes", max_body);
    }
    res.set_content(error_body(message), "application/json");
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
  return port;
}

void HttpServer::run() { impl_->server.listen_after_bind(); }

void HttpServer::stop() { impl_->server.stop(); }

void HttpServer::wait_until_ready() const {
  while (!impl_->server.is_running()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
}

}  // namespace auvplan::service
