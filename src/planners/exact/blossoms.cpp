// The blossom (2-matching) separation of Separator (separation.hpp): the fast heuristic on
// the fractional support and the exact one on a Gomory-Hu tree, and the blossom's sparsest
// form. Apart from separation.cpp, which holds the GSECs and the logical cuts.
#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <string>

#include "separation.hpp"

namespace auvplan::exact {

// Handles H: the components of the edges with 0 < x_e < 1; teeth T: any edges of
// delta(H) (chosen below). Adding the degree rows of H (2 x(E(H)) + x(delta(H)) = 2 y(H) - c, c the
// path ends in H) to x_e <= 1 on T and dividing by 2 gives, for integral vectors,
//   x(E(H)) + x(T) <= y(H) + floor((|T| - c) / 2),
// a Chvatal-Gomory cut, globally valid, not implied by the LP when |T| - c is odd.
int Separator::separate_blossoms(std::vector<SparseRow>& out) {
  const auto n = static_cast<NodeIndex>(model_.nodes());
  constexpr double kOne = 1.0 - 1e-6;
  for (NodeIndex i = 0; i < n; ++i) parent_[static_cast<std::size_t>(i)] = i;
  std::vector<std::uint8_t> touched(static_cast<std::size_t>(n), 0);
  const auto& pairs = model_.pairs();
  for (const int pi : support_) {
    const Pair& p = pairs[static_cast<std::size_t>(pi)];
    const double v = travel_value(p);
    if (v > kSupport && v < kOne) {
      const int ra = find(p.a);
      const int rb = find(p.b);
      if (ra != rb) parent_[static_cast<std::size_t>(ra)] = rb;
      touched[static_cast<std::size_t>(p.a)] = touched[static_cast<std::size_t>(p.b)] = 1;
    }
  }
  // Per root: x(E(H)) - y(H), the path ends it holds, and the edges of delta(H) in the support.
  std::vector<double> inner(static_cast<std::size_t>(n), 0.0);
  std::vector<int> ends(static_cast<std::size_t>(n), 0);
  std::vector<int> root(static_cast<std::size_t>(n), -1);
  std::vector<std::vector<int>> crossing(static_cast<std::size_t>(n));
  for (NodeIndex i = 0; i < n; ++i) {
    if (touched[static_cast<std::size_t>(i)] == 0) continue;
    const int r = find(i);
    root[static_cast<std::size_t>(i)] = r;
    inner[static_cast<std::size_t>(r)] -= y_[static_cast<std::size_t>(i)];
    if (!model_.closed() && (i == model_.start() || i == model_.destination())) {
      ++ends[static_cast<std::size_t>(r)];
    }
  }
  for (const int pi : support_) {
    const Pair& p = pairs[static_cast<std::size_t>(pi)];
    const int ra = root[static_cast<std::size_t>(p.a)];
    const int rb = root[static_cast<std::size_t>(p.b)];
    if (ra < 0 && rb < 0) continue;
    const double v = travel_value(p);
    if (ra == rb) {
      inner[static_cast<std::size_t>(ra)] += v;
    } else if (v > kSupport) {
      for (const int r : {ra, rb}) {
        if (r >= 0) crossing[static_cast<std::size_t>(r)].push_back(pi);
      }
    }
  }
  // Teeth: any subset T of delta(H) gives a valid cut; each tooth adds x_e - 1/2 to the
  // violation, so take the edges above 1/2 and repair the parity by the cheapest flip.
  int found = 0;
  std::vector<int> teeth;
  std::vector<std::uint8_t> in_h(static_cast<std::size_t>(n), 0);
  for (NodeIndex r = 0; r < n; ++r) {
    const auto ru = static_cast<std::size_t>(r);
    if (root[ru] != r) continue;
    int count = 0;
    double lhs = inner[ru];
    int flip = -1;
    double flip_loss = kInfinity;
    for (const int pi : crossing[ru]) {
      const double v = travel_value(pairs[static_cast<std::size_t>(pi)]);
      if (v > 0.5) {
        ++count;
        lhs += v;
      }
      if (std::abs(v - 0.5) < flip_loss) {
        flip_loss = std::abs(v - 0.5);
        flip = pi;
      }
    }
    const bool flipped = (count - ends[ru]) % 2 == 0;
    if (flipped) {
      if (flip < 0) continue;
      const double v = travel_value(pairs[static_cast<std::size_t>(flip)]);
      count += v > 0.5 ? -1 : 1;
      lhs += v > 0.5 ? -v : v;
    }
    const int odd = count - ends[ru];
    if (odd < 1) continue;
    const double rhs = std::floor(0.5 * odd);
    if (lhs <= rhs + kViolation) continue;
    teeth.clear();
    for (const int pi : crossing[ru]) {
      const bool above = travel_value(pairs[static_cast<std::size_t>(pi)]) > 0.5;
      if (above != (flipped && pi == flip)) teeth.push_back(pi);
    }
    for (NodeIndex i = 0; i < n; ++i) {
      in_h[static_cast<std::size_t>(i)] = root[static_cast<std::size_t>(i)] == r ? 1 : 0;
    }
    add_blossom(in_h, teeth, out);
    ++found;
  }
  return found;
}

// Letchford, Reinelt and Theis (2008): with w_e = min(x_e, 1 - x_e), a blossom
//   x(delta(H) \ T) + sum_{e in T} (1 - x_e) >= 1   (|T| - c odd, c the path ends in H)
// is violated iff one is, with T the edges above 1/2 and the parity repaired by the
// cheapest flip, for a handle H among the cuts of a Gomory-Hu tree under w. With the
// degree rows this is the cut x(E(H)) + x(T) <= y(H) + (|T| - c - 1) / 2 used by the
// heuristic; it is emitted on H or on the rest of the support, whichever is smaller.
int Separator::separate_blossoms_exact(std::vector<SparseRow>& out) {
  const auto n = static_cast<NodeIndex>(model_.nodes());
  const auto& pairs = model_.pairs();
  const bool path = !model_.closed();
  std::vector<NodeIndex> nodes;  // support nodes
  std::vector<int> local(static_cast<std::size_t>(n), -1);
  for (NodeIndex i = 0; i < n; ++i) {
    if (model_.node_col(i) >= 0 && y_[static_cast<std::size_t>(i)] > kSupport) {
      local[static_cast<std::size_t>(i)] = static_cast<int>(nodes.size());
      nodes.push_back(i);
    }
  }
  const int m = static_cast<int>(nodes.size());
  if (m < 3) return 0;
  std::vector<int> support;  // pairs with x_e > 0 between support nodes
  std::vector<double> xv;
  MaxFlow flow;
  flow.reset(m);
  for (const int pi : support_) {
    const Pair& p = pairs[static_cast<std::size_t>(pi)];
    const int a = local[static_cast<std::size_t>(p.a)];
    const int b = local[static_cast<std::size_t>(p.b)];
    if (a < 0 || b < 0) continue;
    const double v = travel_value(p);
    if (v <= kSupport) continue;
    support.push_back(pi);
    xv.push_back(v);
    const double w = std::min(v, 1.0 - v);
    if (w > kSupport) flow.add_edge(a, b, w);
  }
  // Gusfield's Gomory-Hu tree: n - 1 minimum cuts, each a candidate handle.
  std::vector<int> parent(static_cast<std::size_t>(m), 0);
  std::vector<std::uint8_t> side(static_cast<std::size_t>(m), 0);
  struct Candidate {
    double violation;
    std::vector<std::uint8_t> in_h;
    std::vector<int> teeth;  // indices into support
  };
  std::vector<Candidate> found;
  std::set<std::string> seen;
  for (int i = 1; i < m; ++i) {
    const int t = parent[static_cast<std::size_t>(i)];
    const double cut = flow.run(i, t, 1.0);
    for (int j = 0; j < m; ++j) side[static_cast<std::size_t>(j)] = flow.source_side(j) ? 1 : 0;
    for (int j = i + 1; j < m; ++j) {
      if (side[static_cast<std::size_t>(j)] != 0 && parent[static_cast<std::size_t>(j)] == t) {
        parent[static_cast<std::size_t>(j)] = i;
      }
    }
    if (cut >= 1.0 - kViolation) continue;
    // Teeth and parity on H = the source side.
    double cost = 0.0;
    int count = 0;
    int ends = 0;
    int flip = -1;
    double flip_cost = kInfinity;
    std::vector<int> teeth;
    for (int k = 0; k < static_cast<int>(support.size()); ++k) {
      const Pair& p = pairs[static_cast<std::size_t>(support[static_cast<std::size_t>(k)])];
      const bool ha = side[static_cast<std::size_t>(local[static_cast<std::size_t>(p.a)])] != 0;
      const bool hb = side[static_cast<std::size_t>(local[static_cast<std::size_t>(p.b)])] != 0;
      if (ha == hb) continue;
      const double v = xv[static_cast<std::size_t>(k)];
      cost += std::min(v, 1.0 - v);
      if (v > 0.5) {
        ++count;
        teeth.push_back(k);
      }
      if (std::abs(1.0 - 2.0 * v) < flip_cost) {
        flip_cost = std::abs(1.0 - 2.0 * v);
        flip = k;
      }
    }
    if (path) {
      for (const NodeIndex e : {model_.start(), model_.destination()}) {
        ends += side[static_cast<std::size_t>(local[static_cast<std::size_t>(e)])];
      }
    }
    if ((count - ends) % 2 == 0) {
      if (flip < 0) continue;
      cost += flip_cost;
      const auto it = std::find(teeth.begin(), teeth.end(), flip);
      if (it != teeth.end()) {
        teeth.erase(it);
      } else {
        teeth.push_back(flip);
      }
    }
    if (cost >= 1.0 - kViolation) continue;
    // Normalise H to the side without the first support node, for de-duplication.
    std::string key(side.size(), '0');
    for (std::size_t j = 0; j < side.size(); ++j) key[j] = (side[j] != side[0]) ? '1' : '0';
    if (!seen.insert(key).second) continue;
    found.push_back({1.0 - cost, std::vector<std::uint8_t>(side.begin(), side.end()), teeth});
  }
  std::sort(found.begin(), found.end(),
            [](const Candidate& a, const Candidate& b) { return a.violation > b.violation; });
  constexpr std::size_t kMaxPerRound = 20;
  if (found.size() > kMaxPerRound) found.resize(kMaxPerRound);
  std::vector<std::uint8_t> in_h(static_cast<std::size_t>(n), 0);
  std::vector<int> teeth;
  for (const Candidate& c : found) {
    for (NodeIndex v = 0; v < n; ++v) {
      const int l = local[static_cast<std::size_t>(v)];
      in_h[static_cast<std::size_t>(v)] = l >= 0 && c.in_h[static_cast<std::size_t>(l)] != 0;
    }
    teeth.clear();
    for (const int k : c.teeth) teeth.push_back(support[static_cast<std::size_t>(k)]);
    add_blossom(in_h, teeth, out);
  }
  return static_cast<int>(found.size());
}

// A blossom x(E(H)) + x(T) <= y(H) + floor((|T| - c) / 2) (|T| - c odd, c the path ends
// in H) in the sparsest, on the columns not fixed, of three forms equal on the degree rows'
// affine hull: on H; on the crossing edges, x(delta(H) \ T) - x(T) >= 1 - |T|; or on the
// complement V \ H (same teeth, c' = the path ends outside H, same parity).
void Separator::add_blossom(const std::vector<std::uint8_t>& in_h, const std::vector<int>& teeth,
                            std::vector<SparseRow>& out) {
  const auto n = static_cast<NodeIndex>(model_.nodes());
  const auto& pairs = model_.pairs();
  tooth_.resize(pairs.size(), 0);
  for (const int pi : teeth) tooth_[static_cast<std::size_t>(pi)] = 1;
  int ends_in = 0;
  if (!model_.closed()) {
    for (const NodeIndex e : {model_.start(), model_.destination()})
      ends_in += in_h[static_cast<std::size_t>(e)];
  }
  const int ends_out = model_.closed() ? 0 : 2 - ends_in;
  // Non-zeros: 0 on H, 1 crossing, 2 on V \ H.
  std::size_t nz[3] = {0, 0, 0};
  for (const int live_pi : live_pairs_) {
    const auto pi = static_cast<std::size_t>(live_pi);
    const Pair& p = pairs[pi];
    const bool ha = in_h[static_cast<std::size_t>(p.a)] != 0;
    const bool hb = in_h[static_cast<std::size_t>(p.b)] != 0;
    std::size_t cols = 0;
    for (const int c : p.travel) cols += live(c) ? 1U : 0U;
    if (ha && hb) nz[0] += cols;
    if (!ha && !hb) nz[2] += cols;
    if (ha != hb) {
      nz[1] += cols;
      if (tooth_[pi] != 0) {
        nz[0] += cols;
        nz[2] += cols;
      }
    }
  }
  for (NodeIndex i = 0; i < n; ++i) {
    if (!live(model_.node_col(i))) continue;
    ++nz[in_h[static_cast<std::size_t>(i)] != 0 ? 0 : 2];
  }
  const int form = static_cast<int>(std::min_element(nz, nz + 3) - nz);
  const auto t = static_cast<int>(teeth.size());
  SparseRow row;
  for (const int live_pi : live_pairs_) {
    const auto pi = static_cast<std::size_t>(live_pi);
    const Pair& p = pairs[pi];
    const bool ha = in_h[static_cast<std::size_t>(p.a)] != 0;
    const bool hb = in_h[static_cast<std::size_t>(p.b)] != 0;
    double coef = 0.0;
    if (form == 0 && ((ha && hb) || tooth_[pi] != 0)) coef = 1.0;
    if (form == 2 && ((!ha && !hb) || tooth_[pi] != 0)) coef = 1.0;
    if (form == 1 && ha != hb) coef = tooth_[pi] != 0 ? -1.0 : 1.0;
    if (coef == 0.0) continue;
    for (const int c : p.travel) {
      if (c >= 0) {
        row.idx.push_back(c);
        row.val.push_back(coef);
      }
    }
  }
  for (const int pi : teeth) tooth_[static_cast<std::size_t>(pi)] = 0;
  if (recording_) {
    row.tag = static_cast<int>(records_.size());
    records_.push_back({true, in_h, teeth, -1, form});
  }
  if (form == 1) {
    row.lo = 1.0 - t;
    row.hi = kInfinity;
  } else {
    for (NodeIndex i = 0; i < n; ++i) {
      const int c = model_.node_col(i);
      if (c < 0 || (in_h[static_cast<std::size_t>(i)] != 0) != (form == 0)) continue;
      row.idx.push_back(c);
      row.val.push_back(-1.0);
    }
    row.lo = -kInfinity;
    row.hi = std::floor(0.5 * static_cast<double>(t - (form == 0 ? ends_in : ends_out)));
  }
  out.push_back(std::move(row));
}

}  // namespace auvplan::exact
