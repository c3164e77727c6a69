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
constexpr double kJoinCapacity = 4.0;  // above any GSEC's need (2 y_k <= 2): a cut never crosses it

struct Scored {
  double violation;
  SparseRow row;
};

}  // namespace

Separator::Separator(const OpModel& model) : model_(model) {
  y_.assign(model.nodes(), 0.0);
  parent_.assign(model.nodes(), 0);
  set_fixed({});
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

void Separator::set_fixed(std::vector<std::uint8_t> fixed) {
  fixed_ = std::move(fixed);
  live_pairs_.clear();
  const auto& pairs = model_.pairs();
  for (std::size_t pi = 0; pi < pairs.size(); ++pi) {
    if (live(pairs[pi].travel[0]) || live(pairs[pi].travel[1])) {
      live_pairs_.push_back(static_cast<int>(pi));
    }
  }
}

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

  // 1. Logical, edge-once and task-implies-travel cuts: cheap, checked on every pair. The
  // pairs with a travel value above 0 are the support: the later steps look at no other.
  std::vector<Scored> logical;
  support_.clear();
  const auto& pairs = model_.pairs();
  for (std::size_t pi = 0; pi < pairs.size(); ++pi) {
    const Pair& p = pairs[pi];
    const double v = travel_value(p);
    if (v > 0.0) support_.push_back(static_cast<int>(pi));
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
  for (const int pi : support_) {
    const Pair& p = pairs[static_cast<std::size_t>(pi)];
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

  // 3. Exact GSEC separation: min s-K cut for every visited super-node K, largest y first.
  // Edges at 1 not touching the start are contracted first: for S holding u but not v
  // (v != s) with x_uv = 1, S + v has x(delta(S + v)) <= x(delta(S)) + 2 y_v - 2 x_uv
  // <= x(delta(S)) (degree rows, y_v <= 1), so some most violated GSEC never splits them.
  // On tree-node LPs (mostly tours with a few fractional edges) the graph shrinks to a few
  // super-nodes.
  for (NodeIndex i = 0; i < n; ++i) parent_[static_cast<std::size_t>(i)] = i;
  for (const int pi : support_) {
    const Pair& p = pairs[static_cast<std::size_t>(pi)];
    if (p.a == s || p.b == s || travel_value(p) < 1.0 - kSupport) continue;
    const int ra = find(p.a);
    const int rb = find(p.b);
    if (ra != rb) parent_[static_cast<std::size_t>(ra)] = rb;
  }
  std::vector<int> super(static_cast<std::size_t>(n), -1);  // node -> super-node
  std::vector<NodeIndex> rep;                               // super-node -> its largest-y node
  for (NodeIndex i = 0; i < n; ++i) {
    const auto r = static_cast<std::size_t>(find(i));
    if (super[r] < 0) {
      super[r] = static_cast<int>(rep.size());
      rep.push_back(i);
    }
    const int k = super[r];
    super[static_cast<std::size_t>(i)] = k;
    NodeIndex& b = rep[static_cast<std::size_t>(k)];
    if (y_[static_cast<std::size_t>(i)] > y_[static_cast<std::size_t>(b)]) b = i;
  }
  const int ns = super[static_cast<std::size_t>(s)];
  flow_.reset(static_cast<int>(rep.size()));
  if (!model_.closed()) flow_.add_edge(ns, super[static_cast<std::size_t>(d)], 1.0);
  for (const int pi : support_) {
    const Pair& p = pairs[static_cast<std::size_t>(pi)];
    const int sa = super[static_cast<std::size_t>(p.a)];
    const int sb = super[static_cast<std::size_t>(p.b)];
    if (sa == sb) continue;
    const double v = travel_value(p);
    if (v > kSupport) flow_.add_edge(sa, sb, v);
  }
  std::vector<int> order;
  for (int k = 0; k < static_cast<int>(rep.size()); ++k) {
    const NodeIndex r = rep[static_cast<std::size_t>(k)];
    if (k != ns && model_.node_col(r) >= 0 && y_[static_cast<std::size_t>(r)] > kViolation) {
      order.push_back(k);
    }
  }
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return y_[static_cast<std::size_t>(rep[static_cast<std::size_t>(a)])] >
           y_[static_cast<std::size_t>(rep[static_cast<std::size_t>(b)])];
  });
  std::vector<std::uint8_t> covered(rep.size(), 0);
  int mincuts = 0;
  for (const int k : order) {
    if (covered[static_cast<std::size_t>(k)] != 0) continue;
    const double need = 2.0 * y_[static_cast<std::size_t>(rep[static_cast<std::size_t>(k)])];
    const double f = flow_.run(ns, k, need);
    if (f >= need - kViolation) {
      // No violated GSEC for k: then none for a later k' (y_k' <= y_k) holds k, since such
      // an S would have x(delta(S)) >= 2 y_k >= 2 y_k'. So k joins the source, by an edge
      // no cut below 2 can cross: later flows find shorter paths (G2 union of mission 3:
      // the GSEC search 55 -> 35 ms over its 190 root rounds, the same cuts).
      flow_.add_edge(ns, k, kJoinCapacity);
      continue;
    }
    // Sink side: super-nodes not reachable from s in the residual graph.
    NodeIndex best = rep[static_cast<std::size_t>(k)];
    for (int j = 0; j < static_cast<int>(rep.size()); ++j) {
      if (!flow_.source_side(j)) covered[static_cast<std::size_t>(j)] = 1;
    }
    for (NodeIndex i = 0; i < n; ++i) {
      in_s[static_cast<std::size_t>(i)] =
          flow_.source_side(super[static_cast<std::size_t>(i)]) ? 0 : 1;
      if (in_s[static_cast<std::size_t>(i)] != 0 &&
          y_[static_cast<std::size_t>(i)] > y_[static_cast<std::size_t>(best)]) {
        best = i;
      }
    }
    add_gsec(in_s, best, out);
    ++mincuts;
  }
  stats_.mincut += mincuts;
  const bool with_gsecs = combine_from_ >= 0 && stats_.rounds > combine_from_;
  if ((mincuts == 0 || with_gsecs) && blossoms_) {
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

bool Separator::live(int c) const {
  return c >= 0 && (fixed_.empty() || fixed_[static_cast<std::size_t>(c)] == 0);
}

void Separator::reform(SparseRow& row) {
  if (row.tag < 0 || row.tag >= static_cast<int>(records_.size())) {
    strip_fixed(row);
    return;
  }
  const Record rec = records_[static_cast<std::size_t>(row.tag)];
  const bool was = recording_;
  recording_ = false;
  std::vector<SparseRow> one;
  if (rec.blossom) {
    add_blossom(rec.set, rec.teeth, one);
  } else {
    write_gsec(rec.set, rec.k, one);
  }
  recording_ = was;
  row = std::move(one.front());
  strip_fixed(row);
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
  const int form = write_gsec(side_, k, out);
  if (recording_) {
    out.back().tag = static_cast<int>(records_.size());
    records_.push_back({false, side_, {}, k, form});
  }
}

int Separator::write_gsec(const std::vector<std::uint8_t>& side, NodeIndex k,
                          std::vector<SparseRow>& out) const {
  const std::size_t n = model_.nodes();
  const bool path = !model_.closed();
  const bool d_in_s = side[static_cast<std::size_t>(model_.destination())] == 1;
  // Forms: 0 cut x(delta(S)) with S = side 1; 1 inner on S; 2 inner on the rest; 3 cut
  // with S = everything but side 2 (the same cut on the LP's support).
  std::size_t nz[4] = {1, 0, 1, 1};
  const auto& pairs = model_.pairs();
  for (const int pi : live_pairs_) {
    const Pair& p = pairs[static_cast<std::size_t>(pi)];
    const int sa = side[static_cast<std::size_t>(p.a)];
    const int sb = side[static_cast<std::size_t>(p.b)];
    const std::size_t cols = (live(p.travel[0]) ? 1U : 0U) + (live(p.travel[1]) ? 1U : 0U);
    if ((sa == 1) != (sb == 1)) nz[0] += cols;
    if ((sa == 2) != (sb == 2)) nz[3] += cols;
    if (sa == 1 && sb == 1) nz[1] += cols;
    if (sa == 2 && sb == 2) nz[2] += cols;
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!live(model_.node_col(static_cast<NodeIndex>(i)))) continue;
    if (side[i] == 1 && static_cast<NodeIndex>(i) != k) ++nz[1];
    if (side[i] == 2) ++nz[2];
  }
  const int form = static_cast<int>(std::min_element(nz, nz + 4) - nz);
  const bool cut_form = form == 0 || form == 3;
  SparseRow row;
  for (const int pi : live_pairs_) {
    const Pair& p = pairs[static_cast<std::size_t>(pi)];
    const int sa = side[static_cast<std::size_t>(p.a)];
    const int sb = side[static_cast<std::size_t>(p.b)];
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
      if (side[i] != form || static_cast<NodeIndex>(i) == k) continue;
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
  return form;
}

double Separator::pair_coefficient(const Record& rec, std::size_t pi) const {
  const Pair& p = model_.pairs()[pi];
  if (rec.blossom) {
    const bool ha = rec.set[static_cast<std::size_t>(p.a)] != 0;
    const bool hb = rec.set[static_cast<std::size_t>(p.b)] != 0;
    const bool tooth =
        std::find(rec.teeth.begin(), rec.teeth.end(), static_cast<int>(pi)) != rec.teeth.end();
    if (rec.form == 0) return (ha && hb) || tooth ? 1.0 : 0.0;
    if (rec.form == 2) return (!ha && !hb) || tooth ? 1.0 : 0.0;
    if (ha == hb) return 0.0;
    return tooth ? -1.0 : 1.0;
  }
  const int sa = rec.set[static_cast<std::size_t>(p.a)];
  const int sb = rec.set[static_cast<std::size_t>(p.b)];
  bool take = false;
  if (rec.form == 0) take = (sa == 1) != (sb == 1);
  if (rec.form == 3) take = (sa == 2) != (sb == 2);
  if (rec.form == 1 || rec.form == 2) take = sa == rec.form && sb == rec.form;
  return take ? 1.0 : 0.0;
}

double Separator::coefficient(int tag, int column) const {
  if (tag < 0 || tag >= static_cast<int>(records_.size())) return 0.0;
  const Column& c = model_.columns()[static_cast<std::size_t>(column)];
  if (c.kind != ColumnKind::Travel) return 0.0;  // node columns are never priced
  return pair_coefficient(records_[static_cast<std::size_t>(tag)],
                          static_cast<std::size_t>(c.pair));
}

void Separator::add_dual(int tag, double dual, std::vector<double>& into) const {
  if (tag < 0 || tag >= static_cast<int>(records_.size()) || dual == 0.0) return;
  const Record& rec = records_[static_cast<std::size_t>(tag)];
  const auto& pairs = model_.pairs();
  for (std::size_t pi = 0; pi < pairs.size(); ++pi) {
    const double a = pair_coefficient(rec, pi);
    if (a == 0.0) continue;
    for (const int c : pairs[pi].travel) {
      if (c >= 0) into[static_cast<std::size_t>(c)] += dual * a;
    }
  }
}

}  // namespace auvplan::exact
