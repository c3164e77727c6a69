// The service over TLS (serve --cert --key), over loopback: a certificate and key made with
// OpenSSL at test time, an OpenSSL client, access control and the connection limits through
// TLS, clients that do not speak TLS or stall its handshake, and the files refused at start.
// Every timeout is configured short, so that no test takes more than a few seconds.

#include <arpa/inet.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/ssl.h>
#include <openssl/x509.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <memory>
#include <thread>

#include "auvplan/model/errors.hpp"
#include "auvplan/service/access.hpp"
#include "auvplan/service/service.hpp"
#include "support/cli_process.hpp"
#include "support/served.hpp"

extern char** environ;

namespace auvplan::service {
namespace {

namespace fs = std::filesystem;
using test::run_cli;
using Clock = std::chrono::steady_clock;

fs::path temp_dir() {
  std::string tmpl = (fs::temp_directory_path() / "auvplan-tls-XXXXXX").string();
  if (mkdtemp(tmpl.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
  return tmpl;
}

double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

void write_file(const fs::path& path, const std::string& text, mode_t mode) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, mode);
  if (fd < 0 || ::fchmod(fd, mode) != 0 ||
      ::write(fd, text.data(), text.size()) != static_cast<ssize_t>(text.size()))
    throw std::runtime_error("cannot write " + path.string());
  ::close(fd);
}

template <typename F>
std::string pem_of(F write) {
  BIO* bio = BIO_new(BIO_s_mem());
  if (bio == nullptr || write(bio) != 1) throw std::runtime_error("PEM write failed");
  char* data = nullptr;
  const long size = BIO_get_mem_data(bio, &data);
  std::string text(data, static_cast<std::size_t>(size));
  BIO_free(bio);
  return text;
}

// A self-signed certificate for "localhost" and its key, as PEM text.
struct Credentials {
  std::string cert, key;
};

Credentials make_credentials(long serial) {
  EVP_PKEY* key = EVP_EC_gen("P-256");
  X509* x = X509_new();
  if (key == nullptr || x == nullptr) throw std::runtime_error("OpenSSL key generation failed");
  X509_set_version(x, 2);
  ASN1_INTEGER_set(X509_get_serialNumber(x), serial);
  X509_gmtime_adj(X509_getm_notBefore(x), -60);
  X509_gmtime_adj(X509_getm_notAfter(x), 86400);
  X509_set_pubkey(x, key);
  X509_NAME* name = X509_get_subject_name(x);
  X509_NAME_add_entry_by_txt(name, "CN", MBSTRING_ASC,
                             reinterpret_cast<const unsigned char*>("localhost"), -1, -1, 0);
  X509_set_issuer_name(x, name);
  if (X509_sign(x, key, EVP_sha256()) == 0) throw std::runtime_error("X509_sign failed");
  Credentials c;
  c.cert = pem_of([x](BIO* b) { return PEM_write_bio_X509(b, x); });
  c.key = pem_of([key](BIO* b) {
    return PEM_write_bio_PrivateKey(b, key, nullptr, nullptr, 0, nullptr, nullptr);
  });
  X509_free(x);
  EVP_PKEY_free(key);
  return c;
}

// Two certificates with their keys, written 0644 (certificates) and 0600 (keys).
class Files {
 public:
  Files() : dir_(temp_dir()) {
    const Credentials a = make_credentials(1);
    const Credentials b = make_credentials(2);
    write_file(cert(), a.cert, 0644);
    write_file(key(), a.key, 0600);
    write_file(dir_ / "other.pem", b.cert, 0644);
    write_file(other_key(), b.key, 0600);
  }
  ~Files() { fs::remove_all(dir_); }
  Files(const Files&) = delete;
  Files& operator=(const Files&) = delete;
  std::string cert() const { return (dir_ / "cert.pem").string(); }
  std::string key() const { return (dir_ / "key.pem").string(); }
  std::string other_key() const { return (dir_ / "other.key").string(); }
  const fs::path& dir() const { return dir_; }

 private:
  fs::path dir_;
};

int connect_to(int port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(port));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (fd < 0 || ::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0)
    throw std::runtime_error("connect");
  // No test waits on the server longer than this, whatever the server does.
  timeval limit{4, 0};
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &limit, sizeof limit);
  ::setsockopt(fd, SOL_SOCKET, SO_SNDTIMEO, &limit, sizeof limit);
  return fd;
}

// True once the peer has closed (or reset) the connection, within `seconds`.
bool closed_within(int fd, double seconds) {
  const auto start = Clock::now();
  char buffer[4096];
  while (seconds_since(start) < seconds) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 20) <= 0) continue;
    if (::recv(fd, buffer, sizeof buffer, 0) <= 0) return true;
  }
  return false;
}

// An OpenSSL client on one connection; no certificate verification, the tests compare the
// certificate the server presents with the one it was given instead.
class TlsClient {
 public:
  explicit TlsClient(int port)
      : ctx_(SSL_CTX_new(TLS_client_method())), fd_(connect_to(port)), ssl_(SSL_new(ctx_)) {
    // OpenSSL writes with write(2): a test writing after the server closed would be killed.
    ::signal(SIGPIPE, SIG_IGN);
    SSL_set_fd(ssl_, fd_);
    SSL_set_tlsext_host_name(ssl_, "localhost");
    connected_ = SSL_connect(ssl_) == 1;
    ERR_clear_error();
  }
  ~TlsClient() {
    SSL_free(ssl_);
    SSL_CTX_free(ctx_);
    ::close(fd_);
  }
  TlsClient(const TlsClient&) = delete;
  TlsClient& operator=(const TlsClient&) = delete;

  bool connected() const { return connected_; }
  std::string peer_certificate() const {
    X509* peer = SSL_get1_peer_certificate(ssl_);
    if (peer == nullptr) return "";
    std::string text = pem_of([peer](BIO* b) { return PEM_write_bio_X509(b, peer); });
    X509_free(peer);
    return text;
  }
  bool send(const std::string& s) {
    std::size_t wrote = 0;
    return connected_ && SSL_write_ex(ssl_, s.data(), s.size(), &wrote) == 1;
  }
  // Everything until the server closes the connection (or the socket's 4 s limit).
  std::string read_all() {
    std::string out;
    char buffer[4096];
    std::size_t n = 0;
    while (connected_ && SSL_read_ex(ssl_, buffer, sizeof buffer, &n) == 1) out.append(buffer, n);
    ERR_clear_error();
    return out;
  }
  // One reply, framed by its Content-Length, leaving the connection open.
  std::string read_reply() {
    std::string out;
    char c = 0;
    std::size_t n = 0;
    while (out.find("\r\n\r\n") == std::string::npos && SSL_read_ex(ssl_, &c, 1, &n) == 1) out += c;
    const auto at = out.find("Content-Length: ");
    std::size_t length = at == std::string::npos ? 0 : std::stoul(out.substr(at + 16));
    while (length > 0 && SSL_read_ex(ssl_, &c, 1, &n) == 1) {
      out += c;
      --length;
    }
    ERR_clear_error();
    return out;
  }
  std::string request(const std::string& target, const std::string& headers = "") {
    send("GET " + target + " HTTP/1.1\r\nHost: localhost\r\n" + headers +
         "Connection: close\r\n\r\n");
    return read_all();
  }

 private:
  SSL_CTX* ctx_;
  int fd_;
  SSL* ssl_;
  bool connected_ = false;
};

// A TLS client whose records pass through the test on their way to the socket, to be sent
// at any pace: its handshake and its requests as bytes on the wire.
class PumpedClient {
 public:
  explicit PumpedClient(int port)
      : ctx_(SSL_CTX_new(TLS_client_method())),
        ssl_(SSL_new(ctx_)),
        in_(BIO_new(BIO_s_mem())),
        out_(BIO_new(BIO_s_mem())),
        fd_(connect_to(port)) {
    SSL_set_bio(ssl_, in_, out_);
    SSL_set_connect_state(ssl_);
  }
  ~PumpedClient() {
    SSL_free(ssl_);
    SSL_CTX_free(ctx_);
    ::close(fd_);
    ERR_clear_error();
  }
  PumpedClient(const PumpedClient&) = delete;
  PumpedClient& operator=(const PumpedClient&) = delete;

  int socket() const { return fd_; }
  // The first flight, not sent: the ClientHello.
  std::string client_hello() {
    SSL_do_handshake(ssl_);
    return output();
  }
  bool handshake() {
    for (int k = 0; k < 100; ++k) {
      const int r = SSL_do_handshake(ssl_);
      if (!send_raw(output())) return false;
      if (r == 1) return true;
      if (SSL_get_error(ssl_, r) != SSL_ERROR_WANT_READ || !receive()) return false;
    }
    return false;
  }
  // `plain` as the TLS records that carry it.
  std::string records(const std::string& plain) {
    std::size_t wrote = 0;
    SSL_write_ex(ssl_, plain.data(), plain.size(), &wrote);
    return output();
  }
  bool send_raw(const std::string& bytes) const {
    return bytes.empty() || ::send(fd_, bytes.data(), bytes.size(), MSG_NOSIGNAL) ==
                                static_cast<ssize_t>(bytes.size());
  }
  // The plaintext the server sends until it closes (or the socket's 4 s limit).
  std::string read_all() {
    std::string out;
    char buffer[16384];
    do {
      for (std::size_t n = 0; SSL_read_ex(ssl_, buffer, sizeof buffer, &n) == 1;)
        out.append(buffer, n);
    } while (receive());
    return out;
  }

 private:
  std::string output() {
    char* data = nullptr;
    const long size = BIO_get_mem_data(out_, &data);
    std::string bytes(data, static_cast<std::size_t>(size));
    (void)BIO_reset(out_);
    return bytes;
  }
  bool receive() {
    char buffer[16384];
    const ssize_t n = ::recv(fd_, buffer, sizeof buffer, 0);
    return n > 0 && BIO_write(in_, buffer, static_cast<int>(n)) == n;
  }

  SSL_CTX* ctx_;
  SSL* ssl_;
  BIO* in_;
  BIO* out_;
  int fd_;
};

double cpu_seconds() {
  rusage u{};
  ::getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec) * 1e-6;
}

int status_of(const std::string& reply) {
  return reply.rfind("HTTP/1.1 ", 0) == 0 ? std::atoi(reply.c_str() + 9) : -1;
}

std::size_t replies_in(const std::string& text) {
  std::size_t count = 0;
  for (auto p = text.find("HTTP/1.1 "); p != std::string::npos; p = text.find("HTTP/1.1 ", p + 1))
    ++count;
  return count;
}

class OverTls : public test::Served {
 protected:
  void start(ServiceOptions o) {
    o.tls = load_tls(files_.cert(), files_.key());
    serve(o, files_.dir() / "service.db");
  }
  std::string certificate_pem() const {
    std::ifstream in(files_.cert());
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }

  Files files_;
};

TEST_F(OverTls, HealthIsServedWithTheGivenCertificate) {
  start(small());
  TlsClient c(port_);
  ASSERT_TRUE(c.connected());
  EXPECT_EQ(c.peer_certificate(), certificate_pem());
  const std::string reply = c.request("/health");
  EXPECT_EQ(status_of(reply), 200) << reply;
  EXPECT_NE(reply.find(R"("status":"ok")"), std::string::npos) << reply;
}

// Between requests a keep-alive connection waits among the idle ones, off its worker; its
// TLS session must come back with it.
TEST_F(OverTls, AKeepAliveConnectionKeepsItsSessionWhileIdle) {
  start(small());
  TlsClient c(port_);
  for (int k = 0; k < 3; ++k) {
    ASSERT_TRUE(c.send("GET /health HTTP/1.1\r\nHost: localhost\r\n\r\n"));
    const std::string reply = c.read_reply();
    EXPECT_EQ(status_of(reply), 200) << k << ": " << reply;
    EXPECT_NE(reply.find(R"("status":"ok")"), std::string::npos) << k << ": " << reply;
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
  }
}

TEST_F(OverTls, TokensAreCheckedThroughTls) {
  ServiceOptions o = small();
  o.tokens = {"s3cret-token-0123456789"};
  start(o);
  EXPECT_EQ(status_of(TlsClient(port_).request("/missions")), 401);
  EXPECT_EQ(status_of(TlsClient(port_).request("/missions", "Authorization: Bearer wrong\r\n")),
            401);
  EXPECT_EQ(status_of(TlsClient(port_).request(
                "/missions", "Authorization: Bearer s3cret-token-0123456789\r\n")),
            200);
  EXPECT_EQ(status_of(TlsClient(port_).request("/health")), 200);
}

TEST_F(OverTls, PlainHttpOnTheTlsPortIsClosedAtOnce) {
  ServiceOptions o = small();
  o.request_timeout = 10;  // a close well before it is the handshake failing, not a deadline
  start(o);
  const int fd = connect_to(port_);
  const std::string get = "GET /health HTTP/1.1\r\nHost: localhost\r\n\r\n";
  ASSERT_EQ(::send(fd, get.data(), get.size(), MSG_NOSIGNAL), static_cast<ssize_t>(get.size()));
  const auto start = Clock::now();
  std::string reply;
  char buffer[4096];
  for (ssize_t n; (n = ::recv(fd, buffer, sizeof buffer, 0)) > 0;)
    reply.append(buffer, static_cast<std::size_t>(n));
  EXPECT_LT(seconds_since(start), 1.0);
  EXPECT_EQ(reply.find("HTTP/1.1"), std::string::npos) << reply;
  ::close(fd);
  EXPECT_EQ(status_of(TlsClient(port_).request("/health")), 200);
}

TEST_F(OverTls, ASilentConnectionHoldsNoWorkerAndIsClosedAfterTheIdleTimeout) {
  ServiceOptions o = small();
  o.workers = 1;
  o.idle_timeout = 1.5;
  start(o);
  const int silent = connect_to(port_);
  const auto start = Clock::now();
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  const auto asked = Clock::now();
  EXPECT_EQ(status_of(TlsClient(port_).request("/health")), 200);
  EXPECT_LT(seconds_since(asked), 0.5);
  EXPECT_TRUE(closed_within(silent, 4.0));
  EXPECT_GT(seconds_since(start), 1.2);
  EXPECT_LT(seconds_since(start), 3.0);
  ::close(silent);
}

// A ClientHello sent a byte every 0.1 s: each byte is on time, the handshake as a whole is
// not, and it is cut at the request deadline while another client is served.
TEST_F(OverTls, ATricklingHandshakeIsCutAtTheRequestDeadline) {
  ServiceOptions o = small();
  o.workers = 2;
  o.idle_timeout = 10;  // a cut before it is the request deadline's
  start(o);
  PumpedClient c(port_);
  const std::string hello = c.client_hello();
  ASSERT_GT(hello.size(), 100U);
  const auto start = Clock::now();
  bool cut = false;
  for (std::size_t k = 0; k < hello.size() && !cut && seconds_since(start) < 4.0; ++k) {
    cut = !c.send_raw(hello.substr(k, 1)) || closed_within(c.socket(), 0.1);
    if (k == 3) {
      EXPECT_EQ(status_of(TlsClient(port_).request("/health")), 200);
    }
  }
  const double took = seconds_since(start);
  EXPECT_TRUE(cut) << "the whole ClientHello was sent, " << hello.size() << " bytes";
  EXPECT_GT(took, 0.8);
  EXPECT_LT(took, 2.5);
}

// A record whose first bytes arrive a second before the rest: OpenSSL keeps them, and the
// connection must wait in poll() for the rest, not call SSL_read in a loop meanwhile.
TEST_F(OverTls, ARecordSplitAcrossAPauseIsWaitedForWithoutSpinning) {
  ServiceOptions o = small();
  o.request_timeout = 3;
  start(o);
  PumpedClient c(port_);
  ASSERT_TRUE(c.handshake());
  const std::string wire =
      c.records("GET /health HTTP/1.1\r\nHost: localhost\r\nConnection: close\r\n\r\n");
  ASSERT_TRUE(c.send_raw(wire.substr(0, 10)));
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const double cpu = cpu_seconds();
  std::this_thread::sleep_for(std::chrono::milliseconds(1000));
  const double spent = cpu_seconds() - cpu;
  ASSERT_TRUE(c.send_raw(wire.substr(10)));
  const std::string reply = c.read_all();
  EXPECT_EQ(status_of(reply), 200) << reply;
  EXPECT_LT(spent, 0.15) << "CPU seconds while the record was incomplete";
}

TEST_F(OverTls, ARequestTrickledAfterTheHandshakeGets408AtTheDeadline) {
  start(small());
  TlsClient c(port_);
  ASSERT_TRUE(c.connected());
  const std::string head = "GET /health HTTP/1.1\r\nHost: localhost\r\nX-Slow: ";
  const auto start = Clock::now();
  bool sent = true;
  for (int k = 0; k < 30 && sent && seconds_since(start) < 3.0; ++k) {
    sent = c.send(std::string(1, head[static_cast<std::size_t>(k) % head.size()]));
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    if (seconds_since(start) > 1.3) break;
  }
  const std::string reply = c.read_all();
  EXPECT_EQ(status_of(reply), 408) << reply;
  EXPECT_LT(seconds_since(start), 2.5);
}

TEST_F(OverTls, HeadLimitsBodyLimitsAndPipeliningHoldThroughTls) {
  start(small());
  std::string many = "GET /health HTTP/1.1\r\nHost: localhost\r\n";
  for (int k = 0; k < 40; ++k) many += "X-H" + std::to_string(k) + ": v\r\n";
  TlsClient headers(port_);
  headers.send(many + "\r\n");
  EXPECT_EQ(status_of(headers.read_all()), 431);

  TlsClient chunked(port_);
  chunked.send(
      "POST /missions HTTP/1.1\r\nHost: localhost\r\nContent-Type: application/json\r\n"
      "Transfer-Encoding: chunked\r\n\r\n");
  const std::string chunk = std::string(16384, ' ');
  bool more = true;
  for (int k = 0; k < 8 && more; ++k) more = chunked.send("4000\r\n" + chunk + "\r\n");
  EXPECT_EQ(status_of(chunked.read_all()), 413);
  EXPECT_NE(TlsClient(port_).request("/missions").find(R"("missions":[])"), std::string::npos);

  TlsClient pipelined(port_);
  pipelined.send(
      "GET /health HTTP/1.1\r\nHost: localhost\r\n\r\n"
      "GET /missions HTTP/1.1\r\nHost: localhost\r\n\r\n"
      "GET /health HTTP/1.1\r\nHost: localhost\r\nConnection: close\r\n\r\n");
  const std::string replies = pipelined.read_all();
  EXPECT_EQ(replies_in(replies), 3U) << replies;
  EXPECT_EQ(status_of(replies), 200) << replies;
}

// --- the files at start ---------------------------------------------------------------------

std::string refusal(const std::string& cert, const std::string& key) {
  try {
    (void)load_tls(cert, key);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(TlsFiles, TheCertificateAndItsKeyAreAccepted) {
  const Files f;
  EXPECT_NE(load_tls(f.cert(), f.key()), nullptr);
  EXPECT_EQ(load_tls("", ""), nullptr);
}

TEST(TlsFiles, AKeyThatIsNotTheCertificatesIsRefusedNamingBoth) {
  const Files f;
  const std::string why = refusal(f.cert(), f.other_key());
  EXPECT_NE(why.find("is not the private key"), std::string::npos) << why;
  EXPECT_NE(why.find(f.cert()), std::string::npos) << why;
  EXPECT_NE(why.find(f.other_key()), std::string::npos) << why;
}

TEST(TlsFiles, AKeyOthersCanReadIsRefused) {
  const Files f;
  ASSERT_EQ(::chmod(f.key().c_str(), 0644), 0);
  const std::string why = refusal(f.cert(), f.key());
  EXPECT_NE(why.find("chmod 600"), std::string::npos) << why;
  EXPECT_NE(why.find("0644"), std::string::npos) << why;
  EXPECT_NE(why.find(f.key()), std::string::npos) << why;
  ASSERT_EQ(::chmod(f.key().c_str(), 0640), 0);
  EXPECT_NE(refusal(f.cert(), f.key()).find("mode 0640"), std::string::npos);
}

TEST(TlsFiles, OneWithoutTheOtherAMissingFileAndBadPemAreRefusedNamingTheFile) {
  const Files f;
  EXPECT_NE(refusal(f.cert(), "").find("--cert \"" + f.cert() + "\" given without --key"),
            std::string::npos);
  EXPECT_NE(refusal("", f.key()).find("--key \"" + f.key() + "\" given without --cert"),
            std::string::npos);
  const std::string missing = (f.dir() / "missing.pem").string();
  EXPECT_NE(refusal(missing, f.key()).find("--cert \"" + missing + "\": No such file"),
            std::string::npos);
  EXPECT_NE(refusal(f.cert(), missing).find("--key \"" + missing + "\": No such file"),
            std::string::npos);
  const std::string junk = (f.dir() / "junk.pem").string();
  write_file(junk, "not a certificate\n", 0600);
  EXPECT_NE(refusal(junk, f.key()).find("no PEM certificate"), std::string::npos);
  EXPECT_NE(refusal(f.cert(), junk).find("no PEM private key"), std::string::npos);
  // The certificate given as the key, and the key as the certificate.
  EXPECT_NE(refusal(f.key(), f.key()).find("no PEM certificate"), std::string::npos);
  ASSERT_EQ(::chmod(f.cert().c_str(), 0600), 0);
  EXPECT_NE(refusal(f.cert(), f.cert()).find("no PEM private key"), std::string::npos);
}

TEST(TlsCli, AMismatchedKeyAndAnOpenKeyFileAreRefusedAtStartWithOneLine) {
  const Files f;
  const std::string db = (f.dir() / "s.db").string();
  std::string err;
  EXPECT_EQ(
      run_cli({"serve", "--db", db, "--port", "0", "--cert", f.cert(), "--key", f.other_key()},
              &err),
      2);
  EXPECT_NE(err.find("is not the private key"), std::string::npos) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  ASSERT_EQ(::chmod(f.key().c_str(), 0644), 0);
  EXPECT_EQ(
      run_cli({"serve", "--db", db, "--port", "0", "--cert", f.cert(), "--key", f.key()}, &err), 2);
  EXPECT_NE(err.find("chmod 600"), std::string::npos) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  EXPECT_EQ(run_cli({"serve", "--db", db, "--port", "0", "--cert", f.cert()}, &err), 2);
  EXPECT_NE(err.find("given without --key"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(db));
}

}  // namespace
}  // namespace auvplan::service
