#include "separation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <string>

namespace auvplan::exact {
namespace {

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
  for (NodeIndex i = 0; i < static_cast<NodeIndex>(model_.nodes()); ++i) {
    const int c = model_.node_col(i);
    y_[static_cast<std::size_t>(i)] = c >= 0 ? x[c] : 0.0;
  }
  separate_logical(out);
  if (separate_components(out) > 0) return static_cast<int>(out.size() - before);
  const int mincuts = separate_gsecs_exact(out);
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

int Separator::separate_logical(std::vector<SparseRow>& out) {
  const double* x = x_;
  const NodeIndex s = model_.start();
  const NodeIndex d = model_.destination();
  const auto& pairs = model_.pairs();
  // 1. Logical, edge-once and task-implies-travel cuts: cheap, checked on every pair. The
  // pairs with a travel value above 0 are the support: the later steps look at no other.
  std::vector<Scored> logical;
  support_.clear();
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

  return static_cast<int>(logical.size());
}

int Separator::separate_components(std::vector<SparseRow>& out) {
  const auto n = static_cast<NodeIndex>(model_.nodes());
  const NodeIndex s = model_.start();
  const NodeIndex d = model_.destination();
  const auto& pairs = model_.pairs();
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
  return components;
}

int Separator::separate_gsecs_exact(std::vector<SparseRow>& out) {
  const auto n = static_cast<NodeIndex>(model_.nodes());
  const NodeIndex s = model_.start();
  const NodeIndex d = model_.destination();
  const auto& pairs = model_.pairs();
  std::vector<std::uint8_t> in_s(static_cast<std::size_t>(n), 0);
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
  return mincuts;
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
