// Placeholder until the OPLib / Tsiligirides readers land (deleted by them).
#include "auvplan/io/oplib.hpp"
#include "auvplan/model/errors.hpp"

namespace auvplan {
MissionSpec oplib_spec_from_text(const std::string& /*text*/, const std::string& source) {
  throw InputError(source, "", "OPLib files are not supported in this build yet");
}
MissionSpec tsiligirides_spec_from_text(const std::string& /*text*/, const std::string& source) {
  throw InputError(source, "", "Tsiligirides files are not supported in this build yet");
}
}  // namespace auvplan
