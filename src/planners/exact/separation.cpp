#include "separation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <string>

namespace auvplan::exact {
namespace {

constexpr double kViolation = 1e-6;  // a cut must be violated by more than this
constexpr double kSupport = 1e-9;    // edges below this value are not in the support graph
constexpr std::size_t kMaxLogicalPerRound = 400;

struct Scored {
  double violation;
  SparseRow row;
};

}  // namespace

Separator::Separator(const OpModel& model) : model_(model) {
  y_.assign(model.nodes(), 0.0);
  parent_.assign(model.nodes(), 0);
}

double Separator::travel_value(const Pair& p) const {
  double v = 0.0;
  for (const int c : p.travel) {
    if (c >= 0) v += x_[c];
  }
  return v;
}

int Separator::find(int i) {
  while (parent_[static_cast<std::size_t>(i)] != i) {
    parent_[static_cast<std::size_t>(i)] =
        parent_[static_cast<std::size_t>(parent_[static_cast<std::size_t>(i)])];
    i = parent_[static_cast<std::size_t>(i)];
  }
  return i;
}

int Separator::separate(const double* x, std::vector<SparseRow>& out) {
  const std::size_t before = out.size();
  const int found = separate_all(x, out);
  if (!fixed_.empty()) {
    for (std::size_t r = before; r < out.size(); ++r) strip_fixed(out[r]);
  }
  return found;
}

void Separator::set_fixed(std::vector<std::uint8_t> fixed) { fixed_ = std::move(fixed); }

void Separator::strip_fixed(SparseRow& row) const {
  if (fixed_.empty()) return;
  std::size_t k = 0;
  for (std::size_t j = 0; j < row.idx.size(); ++j) {
    if (fixed_[static_cast<std::size_t>(row.idx[j])] != 0) continue;
    row.idx[k] = row.idx[j];
    row.val[k] = row.val[j];
    ++k;
  }
  row.idx.resize(k);
  row.val.resize(k);
}

int Separator::separate_all(const double* x, std::vector<SparseRow>& out) {
  x_ = x;
  ++stats_.rounds;
  const std::size_t before = out.size();
  const auto n = static_cast<NodeIndex>(model_.nodes());
  const NodeIndex s = model_.start();
  const NodeIndex d = model_.destination();
  for (NodeIndex i = 0; i < n; ++i) {
    const int c = model_.node_col(i);
    y_[static_cast<std::size_t>(i)] = c >= 0 ? x[c] : 0.0;
  }

  // 1. Logical, edge-once and task-implies-travel cuts: cheap, checked on every pair.
  std::vector<Scored> logical;
  for (const Pair& p : model_.pairs()) {
    const double v = travel_value(p);
    auto travel_row = [&](double hi) {
      SparseRow row;
      for (const int c : p.travel) {
        if (c >= 0) {
          row.idx.push_back(c);
          row.val.push_back(1.0);
        }
      }
      row.lo = -kInfinity;
      row.hi = hi;
      return row;
    };
    for (const NodeIndex end : {p.a, p.b}) {
      if (end == s || end == d) continue;  // y fixed to 1: covered by edge-once
      const double yv = y_[static_cast<std::size_t>(end)];
      if (v > yv + kViolation) {
        SparseRow row = travel_row(0.0);
        row.idx.push_back(model_.node_col(end));
        row.val.push_back(-1.0);
        logical.push_back({v - yv, std::move(row)});
      }
    }
    if (model_.directed() && v > 1.0 + kViolation) logical.push_back({v - 1.0, travel_row(1.0)});
    if (p.task >= 0 && x[p.task] > v + kViolation) {
      SparseRow row = travel_row(0.0);
      for (auto& val : row.val) val = -1.0;
      row.idx.push_back(p.task);
      row.val.push_back(1.0);
      logical.push_back({x[p.task] - v, std::move(row)});
    }
  }
  if (logical.size() > kMaxLogicalPerRound) {
    std::nth_element(logical.begin(), logical.begin() + kMaxLogicalPerRound, logical.end(),
                     [](const Scored& a, const Scored& b) { return a.violation > b.violation; });
    logical.resize(kMaxLogicalPerRound);
  }
  for (auto& l : logical) out.push_back(std::move(l.row));
  stats_.logical += static_cast<std::int64_t>(logical.size());

  // 2. Connected components of the support graph (with the path's dummy edge d-s).
  for (NodeIndex i = 0; i < n; ++i) parent_[static_cast<std::size_t>(i)] = i;
  auto unite = [&](NodeIndex a, NodeIndex b) {
    const int ra = find(a);
    const int rb = find(b);
    if (ra != rb) parent_[static_cast<std::size_t>(ra)] = rb;
  };
  if (!model_.closed()) unite(s, d);
  for (const Pair& p : model_.pairs()) {
    if (travel_value(p) > kSupport) unite(p.a, p.b);
  }
  const int root_s = find(s);
  std::vector<std::uint8_t> in_s(static_cast<std::size_t>(n), 0);
  std::vector<NodeIndex> best_in(static_cast<std::size_t>(n), -1);  // argmax y per component
  for (NodeIndex i = 0; i < n; ++i) {
    if (model_.node_col(i) < 0 || y_[static_cast<std::size_t>(i)] <= kViolation) continue;
    const int r = find(i);
    if (r == root_s) continue;
    NodeIndex& b = best_in[static_cast<std::size_t>(r)];
    if (b < 0 || y_[static_cast<std::size_t>(i)] > y_[static_cast<std::size_t>(b)]) b = i;
  }
  int components = 0;
  for (NodeIndex r = 0; r < n; ++r) {
    const NodeIndex k = best_in[static_cast<std::size_t>(r)];
    if (k < 0) continue;
    for (NodeIndex i = 0; i < n; ++i) in_s[static_cast<std::size_t>(i)] = find(i) == r ? 1 : 0;
    add_gsec(in_s, k, out);
    ++components;
  }
  stats_.component += components;
  if (components > 0) return static_cast<int>(out.size() - before);

  // 3. Exact GSEC separation: min s-k cut for every visited k, largest y first.
  flow_.reset(static_cast<int>(n));
  if (!model_.closed()) flow_.add_edge(s, d, 1.0);
  for (const Pair& p : model_.pairs()) {
    const double v = travel_value(p);
    if (v > kSupport) flow_.add_edge(p.a, p.b, v);
  }
  std::vector<NodeIndex> order;
  for (NodeIndex i = 0; i < n; ++i) {
    if (i != s && model_.node_col(i) >= 0 && y_[static_cast<std::size_t>(i)] > kViolation) {
      order.push_back(i);
    }
  }
  std::stable_sort(order.begin(), order.end(), [&](NodeIndex a, NodeIndex b) {
    return y_[static_cast<std::size_t>(a)] > y_[static_cast<std::size_t>(b)];
  });
  std::vector<std::uint8_t> covered(static_cast<std::size_t>(n), 0);
  int mincuts = 0;
  for (const NodeIndex k : order) {
    if (covered[static_cast<std::size_t>(k)] != 0) continue;
    const double need = 2.0 * y_[static_cast<std::size_t>(k)];
    const double f = flow_.run(s, k, need);
    if (f >= need - kViolation) continue;
    // Sink side: nodes not reachable from s in the residual graph.
    NodeIndex best = k;
    for (NodeIndex i = 0; i < n; ++i) {
      in_s[static_cast<std::size_t>(i)] = flow_.source_side(i) ? 0 : 1;
      if (in_s[static_cast<std::size_t>(i)] != 0) {
        covered[static_cast<std::size_t>(i)] = 1;
        if (y_[static_cast<std::size_t>(i)] > y_[static_cast<std::size_t>(best)]) best = i;
      }
    }
    add_gsec(in_s, best, out);
    ++mincuts;
  }
  stats_.mincut += mincuts;
  if (mincuts == 0 && blossoms_) {
    int found = separate_blossoms(out);
    if (found == 0 && exact_blossoms_) {
      found = separate_blossoms_exact(out);
      stats_.blossom_exact += found;
    }
    stats_.blossom += found;
  }
  return static_cast<int>(out.size() - before);
}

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
  for (const Pair& p : model_.pairs()) {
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
  const auto& pairs = model_.pairs();
  for (int pi = 0; pi < static_cast<int>(pairs.size()); ++pi) {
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
  std::vector<std::uint8_t> is_tooth(pairs.size(), 0);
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
    for (const int pi : crossing[ru]) {
      const bool above = travel_value(pairs[static_cast<std::size_t>(pi)]) > 0.5;
      is_tooth[static_cast<std::size_t>(pi)] = above != (flipped && pi == flip) ? 1 : 0;
    }
    SparseRow row;
    for (int pi = 0; pi < static_cast<int>(pairs.size()); ++pi) {
      const Pair& p = pairs[static_cast<std::size_t>(pi)];
      const bool in_h =
          root[static_cast<std::size_t>(p.a)] == r && root[static_cast<std::size_t>(p.b)] == r;
      if (!in_h && is_tooth[static_cast<std::size_t>(pi)] == 0) continue;
      for (const int c : p.travel) {
        if (c >= 0) {
          row.idx.push_back(c);
          row.val.push_back(1.0);
        }
      }
    }
    for (const int pi : crossing[ru]) is_tooth[static_cast<std::size_t>(pi)] = 0;
    for (NodeIndex i = 0; i < n; ++i) {
      if (root[static_cast<std::size_t>(i)] != r) continue;
      row.idx.push_back(model_.node_col(i));
      row.val.push_back(-1.0);
    }
    row.lo = -kInfinity;
    row.hi = rhs;
    out.push_back(std::move(row));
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
  for (int pi = 0; pi < static_cast<int>(pairs.size()); ++pi) {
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
  std::vector<std::uint8_t> is_tooth(support.size(), 0);
  for (Candidate& c : found) {
    // Emit on H or on its complement within the support (same parity, same violation).
    int h_size = 0;
    for (const auto b : c.in_h) h_size += b;
    if (2 * h_size > m) {
      for (auto& b : c.in_h) b = b != 0 ? 0 : 1;
    }
    int ends = 0;
    if (path) {
      for (const NodeIndex e : {model_.start(), model_.destination()}) {
        ends += c.in_h[static_cast<std::size_t>(local[static_cast<std::size_t>(e)])];
      }
    }
    auto in_h = [&](NodeIndex v) {
      const int l = local[static_cast<std::size_t>(v)];
      return l >= 0 && c.in_h[static_cast<std::size_t>(l)] != 0;
    };
    for (const int k : c.teeth) is_tooth[static_cast<std::size_t>(k)] = 1;
    SparseRow row;
    auto add_pair = [&](const Pair& p) {
      for (const int col : p.travel) {
        if (col >= 0) {
          row.idx.push_back(col);
          row.val.push_back(1.0);
        }
      }
    };
    for (const Pair& p : pairs) {
      if (in_h(p.a) && in_h(p.b)) add_pair(p);
    }
    for (const int k : c.teeth) {
      add_pair(pairs[static_cast<std::size_t>(support[static_cast<std::size_t>(k)])]);
      is_tooth[static_cast<std::size_t>(k)] = 0;
    }
    for (const NodeIndex v : nodes) {
      if (in_h(v)) {
        row.idx.push_back(model_.node_col(v));
        row.val.push_back(-1.0);
      }
    }
    row.lo = -kInfinity;
    row.hi = std::floor(0.5 * static_cast<double>(static_cast<int>(c.teeth.size()) - ends));
    out.push_back(std::move(row));
  }
  return static_cast<int>(found.size());
}

void Separator::add_gsec(const std::vector<std::uint8_t>& in_s, NodeIndex k,
                         std::vector<SparseRow>& out) {
  // Nodes with y = 0 carry no support, so moving them across the cut changes neither its
  // validity nor its violation: they are left out of both sides to keep the row sparse.
  // side: 1 = S (holds k, not the start), 2 = the rest of the support (holds the start).
  const std::size_t n = model_.nodes();
  side_.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const auto v = static_cast<NodeIndex>(i);
    if (model_.node_col(v) < 0 || y_[i] <= kSupport) continue;
    side_[i] = in_s[i] != 0 ? 1 : 2;
  }
  const bool path = !model_.closed();
  const bool d_in_s = side_[static_cast<std::size_t>(model_.destination())] == 1;
  // Forms: 0 cut x(delta(S)) with S = side 1; 1 inner on S; 2 inner on the rest; 3 cut
  // with S = everything but side 2 (the same cut on the LP's support).
  std::size_t nz[4] = {1, 0, 1, 1};
  for (const Pair& p : model_.pairs()) {
    const int sa = side_[static_cast<std::size_t>(p.a)];
    const int sb = side_[static_cast<std::size_t>(p.b)];
    const std::size_t cols = (p.travel[0] >= 0 ? 1U : 0U) + (p.travel[1] >= 0 ? 1U : 0U);
    if ((sa == 1) != (sb == 1)) nz[0] += cols;
    if ((sa == 2) != (sb == 2)) nz[3] += cols;
    if (sa == 1 && sb == 1) nz[1] += cols;
    if (sa == 2 && sb == 2) nz[2] += cols;
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (side_[i] == 1 && static_cast<NodeIndex>(i) != k) ++nz[1];
    if (side_[i] == 2) ++nz[2];
  }
  const int form = static_cast<int>(std::min_element(nz, nz + 4) - nz);
  const bool cut_form = form == 0 || form == 3;
  SparseRow row;
  for (const Pair& p : model_.pairs()) {
    const int sa = side_[static_cast<std::size_t>(p.a)];
    const int sb = side_[static_cast<std::size_t>(p.b)];
    bool take = false;
    if (form == 0) take = (sa == 1) != (sb == 1);
    if (form == 3) take = (sa == 2) != (sb == 2);
    if (form == 1 || form == 2) take = sa == form && sb == form;
    if (!take) continue;
    for (const int c : p.travel) {
      if (c >= 0) {
        row.idx.push_back(c);
        row.val.push_back(1.0);
      }
    }
  }
  if (cut_form) {
    // x(delta(S)) >= 2 y_k - [the path's dummy edge d-s crosses].
    row.idx.push_back(model_.node_col(k));
    row.val.push_back(-2.0);
    row.lo = path && d_in_s ? -1.0 : 0.0;
    row.hi = kInfinity;
  } else {
    // S: x(E(S)) <= y(S) - y_k. The rest R (start in R, k not): x(E(R)) <= y(R) - y_k
    // - [path and d in R].
    for (std::size_t i = 0; i < n; ++i) {
      if (side_[i] != form || static_cast<NodeIndex>(i) == k) continue;
      row.idx.push_back(model_.node_col(static_cast<NodeIndex>(i)));
      row.val.push_back(-1.0);
    }
    row.lo = -kInfinity;
    row.hi = 0.0;
    if (form == 2) {
      row.idx.push_back(model_.node_col(k));
      row.val.push_back(1.0);
      row.hi = path && !d_in_s ? -1.0 : 0.0;
    }
  }
  out.push_back(std::move(row));
}

}  // namespace auvplan::exact
