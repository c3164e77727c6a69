#pragma once
// The GA's variation operators (section V.C.3), on node-sequence chromosomes. All keep the
// first and last genes (start, destination) in place; none allocates beyond the capacity
// the caller reserved. Validation is the caller's: offspring may break structural criteria.

#include <cstddef>
#include <vector>

#include "auvplan/model/mission.hpp"
#include "auvplan/model/rng.hpp"

namespace auvplan::paper {

using Chromosome = std::vector<NodeIndex>;

/// Reverses genes i..j (inclusive), i <= j.
void invert(Chromosome& c, std::size_t i, std::size_t j);
/// Takes the gene at `from` out and puts it back at position `to`.
void move_gene(Chromosome& c, std::size_t from, std::size_t to);
/// Exchanges genes i and j.
void swap_genes(Chromosome& c, std::size_t i, std::size_t j);

struct MutationRates {
  double inversion = 0.2;
  double insertion = 0.2;
  double swap = 0.2;
};

/// Applies inversion, insertion (move_gene) and swap, each independently with its rate, at
/// random interior positions. Chromosomes with fewer than two interior genes are left alone.
void mutate(Rng& rng, const MutationRates& rates, Chromosome& c);

/// Uniform crossover: aligned interior genes both parents have are exchanged with
/// probability `mix` (the paper's 0.5). Parents of different lengths also exchange, with the
/// same probability, their tails from the shorter parent's destination position on, as one
/// more gene: otherwise no operator could change a chromosome's length and the population
/// would keep the lengths it was seeded with. `scratch` is a reusable buffer.
void uniform_crossover(Rng& rng, double mix, Chromosome& a, Chromosome& b, Chromosome& scratch);

}  // namespace auvplan::paper
