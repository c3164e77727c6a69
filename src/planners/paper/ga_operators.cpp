#include "auvplan/planners/paper/ga_operators.hpp"

#include <algorithm>
#include <utility>

namespace auvplan::paper {
namespace {

// Two distinct interior positions (1 .. size-2) of a chromosome with at least two.
std::pair<std::size_t, std::size_t> interior_pair(Rng& rng, std::size_t size) {
  const std::size_t m = size - 2;
  const std::size_t i = 1 + rng.below(m);
  std::size_t j = 1 + rng.below(m - 1);
  if (j >= i) ++j;
  return {i, j};
}

std::ptrdiff_t at(std::size_t i) { return static_cast<std::ptrdiff_t>(i); }

}  // namespace

void invert(Chromosome& c, std::size_t i, std::size_t j) {
  std::reverse(c.begin() + at(i), c.begin() + at(j) + 1);
}

void move_gene(Chromosome& c, std::size_t from, std::size_t to) {
  const auto b = c.begin();
  if (from < to) {
    std::rotate(b + at(from), b + at(from) + 1, b + at(to) + 1);
  } else if (to < from) {
    std::rotate(b + at(to), b + at(from), b + at(from) + 1);
  }
}

void swap_genes(Chromosome& c, std::size_t i, std::size_t j) { std::swap(c[i], c[j]); }

void mutate(Rng& rng, const MutationRates& rates, Chromosome& c) {
  if (c.size() < 4) return;
  if (rng.chance(rates.inversion)) {
    const auto [i, j] = interior_pair(rng, c.size());
    invert(c, std::min(i, j), std::max(i, j));
  }
  if (rng.chance(rates.insertion)) {
    const auto [i, j] = interior_pair(rng, c.size());
    move_gene(c, i, j);
  }
  if (rng.chance(rates.swap)) {
    const auto [i, j] = interior_pair(rng, c.size());
    swap_genes(c, i, j);
  }
}

void uniform_crossover(Rng& rng, double mix, Chromosome& a, Chromosome& b, Chromosome& scratch) {
  const std::size_t shared = std::min(a.size(), b.size());
  for (std::size_t k = 1; k + 1 < shared; ++k) {
    if (rng.chance(mix)) std::swap(a[k], b[k]);
  }
  if (a.size() != b.size() && shared >= 1 && rng.chance(mix)) {
    const std::size_t tail = shared - 1;
    scratch.assign(a.begin() + at(tail), a.end());
    a.resize(tail);
    a.insert(a.end(), b.begin() + at(tail), b.end());
    b.resize(tail);
    b.insert(b.end(), scratch.begin(), scratch.end());
  }
}

}  // namespace auvplan::paper
