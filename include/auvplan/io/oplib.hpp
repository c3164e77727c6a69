#pragma once
// Orienteering benchmark formats: OPLib / TSPLIB-style "TYPE : OP" files and the
// Tsiligirides / Chao path format. Both become node-profit missions (speed 1, so times
// are the format's distances); waypoint ids are the file's 1-based node numbers.
// Formats, distance rules and the mapping: docs/benchmarks.md.

#include <string>
#include <vector>

#include "auvplan/model/mission_spec.hpp"

namespace auvplan {

/// TSPLIB EDGE_WEIGHT_TYPE values auvplan reads.
enum class EdgeWeightType { Euc2d, Ceil2d, Att, Geo, Man2d, Max2d, Explicit };

/// The TSPLIB distance between nodes at (xi, yi) and (xj, yj) by `type`'s rule (EUC_2D:
/// nearest integer; CEIL_2D: ceiling; ATT: pseudo-Euclidean; GEO: coordinates in
/// DDD.MM degrees.minutes, great-circle km with TSPLIB's PI and RRR). Not for Explicit.
double tsplib_distance(EdgeWeightType type, double xi, double yi, double xj, double yj);

/// An OPLib instance as a closed-tour mission from its depot: COST_LIMIT is the time
/// available, node scores are waypoint tasks (priority = score, risk = 1), every pair is a
/// transit-only edge and MissionSpec::distance_matrix holds the TSPLIB distances.
/// InputError "<source>: line N: <FIELD>: <problem>" on any malformed header or section.
/// A well-formed "KEY : value" header line whose KEY is not one the reader knows is skipped
/// and described in `notes` (when given), one line each.
MissionSpec oplib_spec_from_text(const std::string& text, const std::string& source,
                                 std::vector<std::string>* notes = nullptr);

/// A Tsiligirides / Chao instance ("Tmax P", then "x y score" per node) as a path mission
/// from node 1 to node 2 with real-valued Euclidean distances.
MissionSpec tsiligirides_spec_from_text(const std::string& text, const std::string& source);

}  // namespace auvplan
