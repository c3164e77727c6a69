#pragma once
// TLS under the service's own connection stream (http_server.cpp). cpp-httplib's SSLServer
// reads through its own per-request stream, outside the whole-request deadline, the head
// limits and the read-ahead buffer of GuardedStream, so the TLS records are read and
// written here instead: one OpenSSL session per socket, made non-blocking, each wait a
// poll() bounded by the caller's deadline.

#include <openssl/ssl.h>
#include <sys/types.h>

#include <atomic>
#include <chrono>
#include <map>
#include <memory>
#include <mutex>

namespace auvplan::service {

/// The server's certificate and key (load_tls in access.hpp), shared by every session.
class TlsContext {
 public:
  explicit TlsContext(SSL_CTX* ctx) noexcept : ctx_(ctx) {}
  ~TlsContext() { SSL_CTX_free(ctx_); }
  TlsContext(const TlsContext&) = delete;
  TlsContext& operator=(const TlsContext&) = delete;
  SSL_CTX* get() const noexcept { return ctx_; }

 private:
  SSL_CTX* ctx_;
};

/// One connection's TLS session. Used by one thread at a time: the worker serving it.
class TlsConnection {
 public:
  using Clock = std::chrono::steady_clock;
  /// What read() returns when it needs the socket to be ready for `want` first.
  static constexpr ssize_t kAgain = -2;

  TlsConnection(SSL* ssl, int fd) noexcept : ssl_(ssl), fd_(fd) {}
  ~TlsConnection() { SSL_free(ssl_); }
  TlsConnection(const TlsConnection&) = delete;
  TlsConnection& operator=(const TlsConnection&) = delete;

  bool established() const noexcept { return established_; }
  /// Runs the server side of the handshake; false (close the connection) when it fails, when
  /// `until` passes first, or when `stopping` is set.
  bool handshake(Clock::time_point until, const std::atomic<bool>& stopping);
  /// Decrypted bytes wait in the session: the socket may have nothing left to poll for. Not
  /// the bytes of a record still incomplete (SSL_has_pending): read() cannot return those,
  /// and a caller skipping poll() for them would spin.
  bool pending() const noexcept;
  /// One SSL_read: bytes read, 0 at the end of the stream, -1 on an error, or kAgain with
  /// `want` set to the poll() event to wait for before the next call.
  ssize_t read(char* data, std::size_t size, short& want);
  /// All `size` bytes, or -1 on an error or when `until` passes first.
  ssize_t write(const char* data, std::size_t size, Clock::time_point until);
  /// Sends close_notify if the session is sound; does not wait for the peer's.
  void close_notify();

 private:
  SSL* ssl_;
  int fd_;
  bool established_ = false;
  bool failed_ = false;  // after a fatal error OpenSSL forbids SSL_shutdown
};

/// The sessions of a server's connections by socket. A session outlives the worker that
/// made it, for the connection waits for its next request among the idle connections.
class TlsConnections {
 public:
  explicit TlsConnections(std::shared_ptr<const TlsContext> context)
      : context_(std::move(context)) {}

  /// A new session for a socket just accepted, made non-blocking; nullptr if OpenSSL cannot
  /// make one. The idle connections close sockets without telling: a session still kept for
  /// an earlier socket with the same number belongs to a closed connection and is freed.
  TlsConnection* accept(int fd);
  /// The session accept() made for `fd`.
  TlsConnection* find(int fd);
  /// Sends close_notify and frees the session, before the socket is closed.
  void close(int fd);

 private:
  std::shared_ptr<const TlsContext> context_;
  std::mutex mutex_;
  std::map<int, std::unique_ptr<TlsConnection>> by_socket_;
};

}  // namespace auvplan::service
