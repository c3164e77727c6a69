#pragma once
// Access control for the service: bearer tokens from a file, checked in constant time, and
// the rule that only a loopback address may be served without them.

#include <memory>
#include <string>
#include <vector>

namespace auvplan::service {

class TlsContext;

/// The tokens of a token file: one a line, surrounding blanks trimmed, blank lines and lines
/// starting with '#' ignored. InputError (naming the file) when it cannot be read, holds no
/// token, or can be read by its group or others (mode & 077).
std::vector<std::string> read_token_file(const std::string& path);

/// True for "localhost", an IPv4 address in 127.0.0.0/8 and "::1".
bool is_loopback_host(const std::string& host);

/// InputError unless `host` is a loopback address or there are tokens: a service open to
/// the network without them lets anyone who reaches it read and change every mission.
void check_exposure(const std::string& host, const std::vector<std::string>& tokens);

/// True when `presented` equals one of `tokens`. Every token is compared over its whole
/// length, whatever matched before, so the time taken does not reveal a matching prefix.
bool token_matches(const std::string& presented, const std::vector<std::string>& tokens);

/// The TLS credentials of `serve --cert --key`: the PEM certificate (any chain certificates
/// after it in the same file) and its PEM private key, unencrypted, a file only its owner can
/// read or write. Both empty: nullptr (plain HTTP). InputError naming the file when only one
/// is given, a file cannot be read, holds no PEM certificate or key, the key file is open to
/// its group or others (mode & 077), or the key is not the certificate's.
std::shared_ptr<const TlsContext> load_tls(const std::string& cert_file,
                                           const std::string& key_file);

}  // namespace auvplan::service
