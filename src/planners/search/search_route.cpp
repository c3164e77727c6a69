#include "planners/search/search_route.hpp"

#include <algorithm>
#include <cmath>

namespace auvplan::search {

void SearchRoute::assign(const LegTable& table, std::span<const NodeIndex> nodes,
                         std::span<const std::uint8_t> modes) {
  table_ = &table;
  const std::size_t cap = table.size() + 2;
  nodes_.reserve(cap);
  modes_.reserve(cap);
  leg_time_.reserve(cap);
  leg_weight_.reserve(cap);
  fwd_.reserve(cap);
  rev_.reserve(cap);
  bad_.reserve(cap);
  scratch_nodes_.reserve(cap);
  scratch_modes_.reserve(cap);
  pos_.assign(table.size(), -1);
  nodes_.assign(nodes.begin(), nodes.end());
  if (modes.size() + 1 == nodes.size()) {
    modes_.assign(modes.begin(), modes.end());
  } else {
    modes_.assign(nodes.empty() ? 0 : nodes.size() - 1, kTask);
    for (std::size_t p = 0; p + 1 < nodes_.size(); ++p) {
      modes_[p] = table.default_mode(nodes_[p], nodes_[p + 1]);
    }
  }
  recompute();
}

void SearchRoute::recompute() {
  const LegTable& t = *table_;
  m_ = static_cast<int>(nodes_.size()) - 1;
  const auto m = static_cast<std::size_t>(std::max(m_, 0));
  leg_time_.resize(m);
  leg_weight_.resize(m);
  fwd_.resize(m + 1);
  rev_.resize(m + 1);
  bad_.resize(m + 1);
  fwd_[0] = rev_[0] = 0.0;
  bad_[0] = 0;
  if (nodes_.empty()) {
    time_ = weight_ = 0.0;
    return;
  }
  const bool tour = t.closed_tour();
  double node_time = t.node_time(nodes_[0]);
  double weight = t.node_weight(nodes_[0]);
  for (std::size_t p = 0; p < m; ++p) {
    const NodeIndex a = nodes_[p];
    const NodeIndex b = nodes_[p + 1];
    const std::uint8_t mode = modes_[p];
    leg_time_[p] = t.time(a, b, mode);
    leg_weight_[p] = t.weight(a, b, mode);
    fwd_[p + 1] = fwd_[p] + leg_time_[p];
    const double back = t.time(b, a, mode);
    const bool ok = std::isfinite(back);
    rev_[p + 1] = rev_[p] + (ok ? back : 0.0);
    bad_[p + 1] = bad_[p] + (ok ? 0 : 1);
    weight += leg_weight_[p];
    pos_[static_cast<std::size_t>(a)] = static_cast<std::int32_t>(p);
    if (p + 1 < m || !tour) {
      node_time += t.node_time(b);
      weight += t.node_weight(b);
    }
  }
  if (!tour) pos_[static_cast<std::size_t>(nodes_[m])] = static_cast<std::int32_t>(m);
  time_ = node_time + fwd_[m];
  weight_ = weight;
}

void SearchRoute::insert(int p, NodeIndex k, std::uint8_t m1, std::uint8_t m2) {
  const auto at = static_cast<std::size_t>(p);
  nodes_.insert(nodes_.begin() + static_cast<std::ptrdiff_t>(at + 1), k);
  modes_[at] = m1;
  modes_.insert(modes_.begin() + static_cast<std::ptrdiff_t>(at + 1), m2);
  recompute();
}

void SearchRoute::remove(int p, std::uint8_t mode) {
  const auto at = static_cast<std::size_t>(p);
  pos_[static_cast<std::size_t>(nodes_[at])] = -1;
  nodes_.erase(nodes_.begin() + static_cast<std::ptrdiff_t>(at));
  modes_.erase(modes_.begin() + static_cast<std::ptrdiff_t>(at));
  modes_[at - 1] = mode;
  recompute();
}

void SearchRoute::reverse(int i, int j, std::uint8_t m1, std::uint8_t m2) {
  const auto a = static_cast<std::size_t>(i);
  const auto b = static_cast<std::size_t>(j);
  std::reverse(nodes_.begin() + static_cast<std::ptrdiff_t>(a + 1),
               nodes_.begin() + static_cast<std::ptrdiff_t>(b + 1));
  std::reverse(modes_.begin() + static_cast<std::ptrdiff_t>(a + 1),
               modes_.begin() + static_cast<std::ptrdiff_t>(b));
  modes_[a] = m1;
  modes_[b] = m2;
  recompute();
}

void SearchRoute::move_segment(int i, int e, int p, bool reversed, const std::uint8_t modes[3]) {
  auto& out = scratch_nodes_;
  auto& out_modes = scratch_modes_;
  out.clear();
  out_modes.clear();
  // Appends positions [from, to) with the modes of their outgoing legs.
  auto keep = [&](int from, int to) {
    for (int q = from; q < to; ++q) {
      out.push_back(node(q));
      if (q < m_) out_modes.push_back(mode(q));
    }
  };
  auto segment = [&](std::uint8_t exit_mode) {
    if (!reversed) {
      keep(i, e);
      out.push_back(node(e));
    } else {
      for (int q = e; q > i; --q) {
        out.push_back(node(q));
        out_modes.push_back(mode(q - 1));
      }
      out.push_back(node(i));
    }
    out_modes.push_back(exit_mode);
  };
  if (p < i - 1) {
    keep(0, p);
    out.push_back(node(p));
    out_modes.push_back(modes[1]);
    segment(modes[2]);
    keep(p + 1, i - 1);
    out.push_back(node(i - 1));
    out_modes.push_back(modes[0]);
    keep(e + 1, m_ + 1);
  } else {
    keep(0, i - 1);
    out.push_back(node(i - 1));
    out_modes.push_back(modes[0]);
    keep(e + 1, p);
    out.push_back(node(p));
    out_modes.push_back(modes[1]);
    segment(modes[2]);
    keep(p + 1, m_ + 1);
  }
  nodes_.swap(out);
  modes_.swap(out_modes);
  recompute();
}

void SearchRoute::double_bridge(int p1, int p2, int p3) {
  // Cuts the legs p1-1 -> p1, p2-1 -> p2, p3-1 -> p3; the new joins take default modes.
  auto& out = scratch_nodes_;
  auto& out_modes = scratch_modes_;
  out.clear();
  out_modes.clear();
  auto keep = [&](int from, int to) {
    for (int q = from; q < to; ++q) {
      out.push_back(node(q));
      if (q + 1 < to) out_modes.push_back(mode(q));
    }
  };
  keep(0, p1);
  out_modes.push_back(kTask);
  keep(p2, p3);
  out_modes.push_back(kTask);
  keep(p1, p2);
  out_modes.push_back(kTask);
  keep(p3, m_ + 1);
  // Fix the three join modes now that the neighbours are known.
  const int j1 = p1 - 1;
  const int j2 = j1 + (p3 - p2);
  const int j3 = j2 + (p2 - p1);
  for (const int q : {j1, j2, j3}) {
    const auto s = static_cast<std::size_t>(q);
    out_modes[s] = table_->default_mode(out[s], out[s + 1]);
  }
  nodes_.swap(out);
  modes_.swap(out_modes);
  recompute();
}

void SearchRoute::swap(int p, int q, const std::uint8_t* modes) {
  const auto a = static_cast<std::size_t>(p);
  const auto b = static_cast<std::size_t>(q);
  std::swap(nodes_[a], nodes_[b]);
  modes_[a - 1] = modes[0];
  if (q == p + 1) {
    modes_[a] = modes[1];
    modes_[b] = modes[2];
  } else {
    modes_[a] = modes[1];
    modes_[b - 1] = modes[2];
    modes_[b] = modes[3];
  }
  recompute();
}

void SearchRoute::replace_run(int p, int len, std::span<const NodeIndex> ks,
                              const std::uint8_t* modes) {
  const auto at = static_cast<std::ptrdiff_t>(p);
  for (int q = p; q < p + len; ++q) pos_[static_cast<std::size_t>(node(q))] = -1;
  nodes_.erase(nodes_.begin() + at, nodes_.begin() + at + len);
  nodes_.insert(nodes_.begin() + at, ks.begin(), ks.end());
  // Legs p-1 .. p+len-1 become legs p-1 .. p-1+ks.size().
  modes_.erase(modes_.begin() + at - 1, modes_.begin() + at + len);
  modes_.insert(modes_.begin() + at - 1, modes, modes + ks.size() + 1);
  recompute();
}

void SearchRoute::set_mode(int p, std::uint8_t mode) {
  modes_[static_cast<std::size_t>(p)] = mode;
  recompute();
}

Route SearchRoute::to_route() const {
  Route r;
  r.nodes = nodes_;
  if (table_ != nullptr && table_->allow_transit()) {
    r.transit.assign(modes_.begin(), modes_.end());
    if (std::none_of(r.transit.begin(), r.transit.end(), [](std::uint8_t x) { return x != 0; })) {
      r.transit.clear();
    }
  }
  return r;
}

}  // namespace auvplan::search
