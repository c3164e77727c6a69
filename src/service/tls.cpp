#include "tls.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/x509.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <string>

#include "auvplan/model/errors.hpp"
#include "auvplan/service/access.hpp"

namespace auvplan::service {

namespace {

using Clock = TlsConnection::Clock;

// --- the files ------------------------------------------------------------------------------

constexpr long kMaxPemBytes = 1L << 20;

[[noreturn]] void refuse(const char* option, const std::string& path, const std::string& problem) {
  throw InputError(fmt::format("{} \"{}\": {}", option, path, problem));
}

// Opened first and checked on the descriptor, so the mode checked is that of the file read
// (as for --token-file). A private key others can read is refused like a token file.
std::string read_pem_file(const char* option, const std::string& path, bool secret) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOCTTY | O_NONBLOCK);
  if (fd < 0) refuse(option, path, std::strerror(errno));
  struct stat st {};
  std::string text;
  const bool ok = ::fstat(fd, &st) == 0;
  const int stat_errno = errno;
  const bool open = S_ISREG(st.st_mode) && (!secret || (st.st_mode & 077) == 0);
  if (ok && open && st.st_size <= kMaxPemBytes) {
    char buffer[4096];
    for (ssize_t n; (n = ::read(fd, buffer, sizeof buffer)) > 0;)
      text.append(buffer, static_cast<std::size_t>(n));
  }
  ::close(fd);
  if (!ok) refuse(option, path, std::strerror(stat_errno));
  if (!S_ISREG(st.st_mode)) refuse(option, path, "not a regular file");
  if (secret && (st.st_mode & 077) != 0) {
    refuse(option, path,
           fmt::format("a private key readable or writable by others (mode {:04o}); run chmod "
                       "600 on it",
                       st.st_mode & 07777));
  }
  if (st.st_size > kMaxPemBytes) refuse(option, path, "larger than 1 MiB");
  return text;
}

// The reason of OpenSSL's latest error, for the messages that can only repeat it.
std::string openssl_reason() {
  const unsigned long code = ERR_peek_last_error();
  const char* reason = code != 0 ? ERR_reason_error_string(code) : nullptr;
  ERR_clear_error();
  return reason != nullptr ? reason : "unknown OpenSSL error";
}

struct BioFree {
  void operator()(BIO* b) const { BIO_free(b); }
};
struct X509Free {
  void operator()(X509* x) const { X509_free(x); }
};
struct KeyFree {
  void operator()(EVP_PKEY* k) const { EVP_PKEY_free(k); }
};
struct CtxFree {
  void operator()(SSL_CTX* c) const { SSL_CTX_free(c); }
};

std::unique_ptr<BIO, BioFree> memory_bio(const std::string& text) {
  return std::unique_ptr<BIO, BioFree>(BIO_new_mem_buf(text.data(), static_cast<int>(text.size())));
}

// Called only for an encrypted key: there is no one to ask for its passphrase.
int no_passphrase(char*, int, int, void* asked) {
  *static_cast<bool*>(asked) = true;
  return -1;
}

// The certificate, then any chain certificates after it in the same file.
void use_certificates(SSL_CTX* ctx, const std::string& path, const std::string& text,
                      std::unique_ptr<X509, X509Free>& leaf) {
  const auto bio = memory_bio(text);
  leaf.reset(PEM_read_bio_X509_AUX(bio.get(), nullptr, nullptr, nullptr));
  if (!leaf) refuse("--cert", path, "no PEM certificate in it (-----BEGIN CERTIFICATE-----)");
  if (SSL_CTX_use_certificate(ctx, leaf.get()) != 1) refuse("--cert", path, openssl_reason());
  while (X509* next = PEM_read_bio_X509(bio.get(), nullptr, nullptr, nullptr)) {
    if (SSL_CTX_add0_chain_cert(ctx, next) != 1) {
      X509_free(next);
      refuse("--cert", path, "chain certificate refused: " + openssl_reason());
    }
  }
  ERR_clear_error();  // the end of the file, reported as an error by the loop's last read
}

void use_key(SSL_CTX* ctx, const std::string& path, const std::string& text, X509* leaf,
             const std::string& cert_path) {
  const auto bio = memory_bio(text);
  bool asked = false;
  const std::unique_ptr<EVP_PKEY, KeyFree> key(
      PEM_read_bio_PrivateKey(bio.get(), nullptr, no_passphrase, &asked));
  ERR_clear_error();
  if (!key && asked) {
    refuse("--key", path,
           "an encrypted private key; give it unencrypted (openssl pkey -in KEY -out NEW), "
           "mode 600");
  }
  if (!key) refuse("--key", path, "no PEM private key in it (-----BEGIN PRIVATE KEY-----)");
  if (X509_check_private_key(leaf, key.get()) != 1) {
    ERR_clear_error();
    throw InputError(
        fmt::format("--key \"{}\" is not the private key of the certificate in "
                    "--cert \"{}\"",
                    path, cert_path));
  }
  if (SSL_CTX_use_PrivateKey(ctx, key.get()) != 1) refuse("--key", path, openssl_reason());
}

// --- the socket -----------------------------------------------------------------------------

// The socket BIO of OpenSSL writes with write(2), which raises SIGPIPE on a connection the
// peer has closed; this one sends with MSG_NOSIGNAL like the plain connections do.
int socket_of(BIO* b) { return static_cast<int>(reinterpret_cast<std::intptr_t>(BIO_get_data(b))); }

bool retry(int err) { return err == EAGAIN || err == EWOULDBLOCK || err == EINTR; }

int bio_write(BIO* b, const char* data, int size) {
  BIO_clear_retry_flags(b);
  const ssize_t n = ::send(socket_of(b), data, static_cast<std::size_t>(size), MSG_NOSIGNAL);
  if (n < 0 && retry(errno)) BIO_set_retry_write(b);
  return static_cast<int>(n);
}

int bio_read(BIO* b, char* data, int size) {
  BIO_clear_retry_flags(b);
  const ssize_t n = ::recv(socket_of(b), data, static_cast<std::size_t>(size), 0);
  if (n < 0 && retry(errno)) BIO_set_retry_read(b);
  return static_cast<int>(n);
}

long bio_ctrl(BIO*, int cmd, long, void*) { return cmd == BIO_CTRL_FLUSH ? 1 : 0; }

int bio_create(BIO* b) {
  BIO_set_init(b, 1);
  return 1;
}

const BIO_METHOD* socket_method() {
  static BIO_METHOD* const method = [] {
    BIO_METHOD* m = BIO_meth_new(BIO_get_new_index() | BIO_TYPE_SOURCE_SINK, "auvplan socket");
    if (m != nullptr) {
      BIO_meth_set_write(m, bio_write);
      BIO_meth_set_read(m, bio_read);
      BIO_meth_set_ctrl(m, bio_ctrl);
      BIO_meth_set_create(m, bio_create);
    }
    return m;
  }();
  return method;
}

// Waits until the socket is ready for `events`; false once `until` passes or `stopping` is
// set (checked every 100 ms, as the plain connections do).
bool wait_for(int fd, short events, Clock::time_point until, const std::atomic<bool>* stopping) {
  for (;;) {
    if (stopping != nullptr && *stopping) return false;
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(until - Clock::now());
    if (left.count() <= 0) return false;
    pollfd p{fd, events, 0};
    const int r = ::poll(&p, 1, static_cast<int>(std::min<long long>(left.count(), 100)));
    if (r > 0) return true;
    if (r < 0 && errno != EINTR) return false;
  }
}

// The poll() event an SSL call that could not go on waits for, or 0 for a fatal error.
short wanted(SSL* ssl, int result) {
  switch (SSL_get_error(ssl, result)) {
    case SSL_ERROR_WANT_READ:
      return POLLIN;
    case SSL_ERROR_WANT_WRITE:
      return POLLOUT;
    default:
      return 0;
  }
}

}  // namespace

std::shared_ptr<const TlsContext> load_tls(const std::string& cert_file,
                                           const std::string& key_file) {
  if (cert_file.empty() != key_file.empty()) {
    throw InputError(
        cert_file.empty()
            ? fmt::format("--key \"{}\" given without --cert: TLS needs both", key_file)
            : fmt::format("--cert \"{}\" given without --key: TLS needs both", cert_file));
  }
  if (cert_file.empty()) return nullptr;
  // Both files are read before either is parsed: a missing key is reported as such even
  // when the certificate is bad too.
  const std::string cert_text = read_pem_file("--cert", cert_file, false);
  const std::string key_text = read_pem_file("--key", key_file, true);
  std::unique_ptr<SSL_CTX, CtxFree> ctx(SSL_CTX_new(TLS_server_method()));
  if (!ctx) throw IoError("cannot create a TLS context: " + openssl_reason());
  SSL_CTX_set_min_proto_version(ctx.get(), TLS1_2_VERSION);
  // Renegotiation would run a handshake outside the request deadline; an EOF without
  // close_notify is read as the end of the stream, as on a plain connection.
  SSL_CTX_set_options(ctx.get(), SSL_OP_NO_RENEGOTIATION | SSL_OP_IGNORE_UNEXPECTED_EOF);
  // Idle connections keep their session but not its record buffers (about 34 KB).
  SSL_CTX_set_mode(ctx.get(), SSL_MODE_RELEASE_BUFFERS);
  // Resumption uses stateless tickets; no server-side cache grows with the clients.
  SSL_CTX_set_session_cache_mode(ctx.get(), SSL_SESS_CACHE_OFF);
  std::unique_ptr<X509, X509Free> leaf;
  use_certificates(ctx.get(), cert_file, cert_text, leaf);
  use_key(ctx.get(), key_file, key_text, leaf.get(), cert_file);
  return std::make_shared<const TlsContext>(ctx.release());
}

bool TlsConnection::handshake(Clock::time_point until, const std::atomic<bool>& stopping) {
  for (;;) {
    ERR_clear_error();
    const int r = SSL_accept(ssl_);
    if (r == 1) {
      established_ = true;
      return true;
    }
    const short want = wanted(ssl_, r);
    if (want == 0) {
      failed_ = true;
      ERR_clear_error();
      return false;
    }
    if (!wait_for(fd_, want, until, &stopping)) return false;
  }
}

bool TlsConnection::pending() const noexcept { return SSL_pending(ssl_) > 0; }

ssize_t TlsConnection::read(char* data, std::size_t size, short& want) {
  ERR_clear_error();
  std::size_t got = 0;
  const int r = SSL_read_ex(ssl_, data, size, &got);
  if (r == 1) return static_cast<ssize_t>(got);
  if (SSL_get_error(ssl_, r) == SSL_ERROR_ZERO_RETURN) return 0;
  want = wanted(ssl_, r);
  if (want != 0) return kAgain;
  failed_ = true;
  ERR_clear_error();
  return -1;
}

ssize_t TlsConnection::write(const char* data, std::size_t size, Clock::time_point until) {
  std::size_t done = 0;
  while (done < size) {
    ERR_clear_error();
    std::size_t wrote = 0;
    // Without partial writes SSL_write_ex succeeds once all is sent; after a WANT_* it is
    // called again with the same arguments, as OpenSSL requires.
    const int r = SSL_write_ex(ssl_, data + done, size - done, &wrote);
    if (r == 1) {
      done += wrote;
      continue;
    }
    const short want = wanted(ssl_, r);
    if (want == 0) {
      failed_ = true;
      ERR_clear_error();
      return -1;
    }
    if (!wait_for(fd_, want, until, nullptr)) return -1;
  }
  return static_cast<ssize_t>(size);
}

void TlsConnection::close_notify() {
  if (!established_ || failed_) return;
  ERR_clear_error();
  (void)SSL_shutdown(ssl_);
  ERR_clear_error();
}

TlsConnection* TlsConnections::accept(int fd) {
  {
    const std::lock_guard lock(mutex_);
    by_socket_.erase(fd);
  }
  const int flags = ::fcntl(fd, F_GETFL);
  SSL* ssl = SSL_new(context_->get());
  BIO* bio = socket_method() != nullptr ? BIO_new(socket_method()) : nullptr;
  if (flags < 0 || ::fcntl(fd, F_SETFL, flags | O_NONBLOCK) != 0 || ssl == nullptr ||
      bio == nullptr) {
    BIO_free(bio);
    SSL_free(ssl);
    ERR_clear_error();
    return nullptr;
  }
  BIO_set_data(bio, reinterpret_cast<void*>(static_cast<std::intptr_t>(fd)));
  SSL_set_bio(ssl, bio, bio);  // the session owns the BIO, which never closes the socket
  SSL_set_accept_state(ssl);
  auto session = std::make_unique<TlsConnection>(ssl, fd);
  TlsConnection* made = session.get();
  const std::lock_guard lock(mutex_);
  by_socket_.emplace(fd, std::move(session));
  return made;
}

TlsConnection* TlsConnections::find(int fd) {
  const std::lock_guard lock(mutex_);
  const auto it = by_socket_.find(fd);
  return it != by_socket_.end() ? it->second.get() : nullptr;
}

void TlsConnections::close(int fd) {
  std::unique_ptr<TlsConnection> session;
  {
    const std::lock_guard lock(mutex_);
    const auto it = by_socket_.find(fd);
    if (it == by_socket_.end()) return;
    session = std::move(it->second);
    by_socket_.erase(it);
  }
  session->close_notify();
}

}  // namespace auvplan::service
