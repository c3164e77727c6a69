#pragma once
// Escaping for the XML the exports and plots write (KML, SVG).

#include <string>
#include <string_view>

namespace auvplan {

/// `text` with & < > " ' replaced by entities.
std::string xml_escape(std::string_view text);

}  // namespace auvplan
