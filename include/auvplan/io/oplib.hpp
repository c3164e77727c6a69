#pragma once
// Orienteering benchmark formats: OPLib / TSPLIB-style "TYPE : OP" files and the
// Tsiligirides / Chao path format. Both become node-profit missions (speed 1, so times
// are the format's distances); waypoint ids are the file's 1-based node numbers.

#include <string>

#include "auvplan/model/mission_spec.hpp"

namespace auvplan {

MissionSpec oplib_spec_from_text(const std::string& text, const std::string& source);
MissionSpec tsiligirides_spec_from_text(const std::string& text, const std::string& source);

}  // namespace auvplan
