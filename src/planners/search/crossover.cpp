#include "planners/search/crossover.hpp"

namespace auvplan::search {

bool crossover(const LegTable& t, const SearchRoute& a, const SearchRoute& b, Rng& rng,
               std::vector<NodeIndex>& nodes, SearchRoute& child) {
  // Count the shared interior waypoints, then pick one of them uniformly.
  int shared = 0;
  for (int p = 1; p < a.legs(); ++p) {
    const int q = b.position(a.node(p));
    if (q >= 1 && q < b.legs()) ++shared;
  }
  if (shared == 0) return false;
  int pick = static_cast<int>(rng.below(static_cast<std::uint64_t>(shared)));
  int cut_a = -1;
  for (int p = 1; p < a.legs() && cut_a < 0; ++p) {
    const int q = b.position(a.node(p));
    if (q >= 1 && q < b.legs() && pick-- == 0) cut_a = p;
  }
  const int cut_b = b.position(a.node(cut_a));
  nodes.assign(a.nodes().begin(), a.nodes().begin() + cut_a + 1);
  for (int q = cut_b + 1; q < b.legs(); ++q) {
    const NodeIndex v = b.node(q);
    if (a.position(v) >= 0 && a.position(v) <= cut_a) continue;  // already in the head
    if (!t.usable(nodes.back(), v)) continue;
    nodes.push_back(v);
  }
  const NodeIndex end = t.destination();
  while (nodes.size() > 1 && !t.usable(nodes.back(), end)) nodes.pop_back();
  if (!t.usable(nodes.back(), end)) return false;
  nodes.push_back(end);
  if (t.closed_tour() && nodes.size() < 4) return false;
  child.assign(t, nodes, {});
  return true;
}

}  // namespace auvplan::search
