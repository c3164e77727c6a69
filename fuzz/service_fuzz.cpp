// The service's request handling without the socket: an input is "METHOD PATH\nBODY" (no
// space: the whole first line is the method and the path is "/"; no newline: no body),
// given to Service::handle on a service with mission 1 (service_scratch.hpp). Every reply
// must be a status below 500 (or 503) with a JSON body; the seeds (scripts/fuzz.sh) are the
// missions of tests/data/good, the events of fuzz/seeds/event and the plan requests of
// fuzz/seeds/plan on their routes.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_common.hpp"
#include "service_scratch.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static auvplan::fuzz::ServiceScratch scratch("service");
  const std::string text = auvplan::fuzz::as_text(data, size);
  const std::size_t eol = text.find('\n');
  const std::string line = text.substr(0, eol);
  const std::string body = eol == std::string::npos ? "" : text.substr(eol + 1);
  const std::size_t space = line.find(' ');
  const std::string method = line.substr(0, space);
  const std::string path = space == std::string::npos ? "/" : line.substr(space + 1);
  auvplan::service::Service& service = scratch.next([] {});
  const auvplan::service::Response r = service.handle(method, path, body);
  auvplan::fuzz::check_reply(r.status, r.body, method + " " + path);
  return 0;
}
