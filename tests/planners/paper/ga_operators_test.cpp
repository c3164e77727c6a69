#include "auvplan/planners/paper/ga_operators.hpp"

#include <gtest/gtest.h>

#include <algorithm>

namespace auvplan::paper {
namespace {

TEST(GaOperators, InvertReversesTheSegment) {
  Chromosome c{0, 1, 2, 3, 4, 5};
  invert(c, 1, 3);
  EXPECT_EQ(c, (Chromosome{0, 3, 2, 1, 4, 5}));
}

TEST(GaOperators, MoveGeneShiftsTheOthers) {
  Chromosome c{0, 1, 2, 3, 4, 5};
  move_gene(c, 1, 3);
  EXPECT_EQ(c, (Chromosome{0, 2, 3, 1, 4, 5}));
  move_gene(c, 4, 1);
  EXPECT_EQ(c, (Chromosome{0, 4, 2, 3, 1, 5}));
  move_gene(c, 2, 2);
  EXPECT_EQ(c, (Chromosome{0, 4, 2, 3, 1, 5}));
}

TEST(GaOperators, SwapExchangesTwoGenes) {
  Chromosome c{0, 1, 2, 3};
  swap_genes(c, 1, 2);
  EXPECT_EQ(c, (Chromosome{0, 2, 1, 3}));
}

TEST(GaOperators, MutationKeepsEndsAndGeneSet) {
  Rng rng(3);
  const MutationRates always{1.0, 1.0, 1.0};
  bool changed = false;
  for (int trial = 0; trial < 200; ++trial) {
    Chromosome c{7, 1, 2, 3, 4, 5, 9};
    mutate(rng, always, c);
    EXPECT_EQ(c.front(), 7);
    EXPECT_EQ(c.back(), 9);
    Chromosome sorted = c;
    std::sort(sorted.begin(), sorted.end());
    EXPECT_EQ(sorted, (Chromosome{1, 2, 3, 4, 5, 7, 9}));
    changed = changed || c != Chromosome{7, 1, 2, 3, 4, 5, 9};
  }
  EXPECT_TRUE(changed);
  // Too short to rearrange: left alone.
  Chromosome tiny{7, 1, 9};
  mutate(rng, always, tiny);
  EXPECT_EQ(tiny, (Chromosome{7, 1, 9}));
}

TEST(GaOperators, UniformCrossoverMixesAlignedGenesAndKeepsEnds) {
  Rng rng(5);
  Chromosome scratch;
  int mixed = 0;
  for (int trial = 0; trial < 200; ++trial) {
    Chromosome a{0, 1, 2, 3, 9};
    Chromosome b{0, 5, 6, 7, 9};
    uniform_crossover(rng, 0.5, a, b, scratch);
    ASSERT_EQ(a.size(), 5U);
    ASSERT_EQ(b.size(), 5U);
    for (std::size_t k = 1; k < 4; ++k) {
      // Each position holds the pair {k, k+4} split between the children.
      EXPECT_EQ(std::min(a[k], b[k]), static_cast<NodeIndex>(k));
      EXPECT_EQ(std::max(a[k], b[k]), static_cast<NodeIndex>(k + 4));
    }
    EXPECT_EQ(a.front(), 0);
    EXPECT_EQ(a.back(), 9);
    mixed += a != Chromosome{0, 1, 2, 3, 9};
  }
  EXPECT_GT(mixed, 150);  // all but 1/16 of trials on average exchange something
}

TEST(GaOperators, UniformCrossoverCanExchangeLengths) {
  Rng rng(11);
  Chromosome scratch;
  bool swapped_lengths = false;
  for (int trial = 0; trial < 100; ++trial) {
    Chromosome a{0, 1, 9};
    Chromosome b{0, 5, 6, 7, 9};
    uniform_crossover(rng, 0.5, a, b, scratch);
    EXPECT_EQ(a.size() + b.size(), 8U);
    EXPECT_EQ(a.front(), 0);
    EXPECT_EQ(b.front(), 0);
    EXPECT_EQ(a.back(), 9);
    EXPECT_EQ(b.back(), 9);
    if (a.size() == 5) {
      swapped_lengths = true;
      EXPECT_EQ(a[2], 6);  // b's tail moved over
      EXPECT_EQ(a[3], 7);
    }
  }
  EXPECT_TRUE(swapped_lengths);
  // mix = 0 changes nothing.
  Chromosome a{0, 1, 9};
  Chromosome b{0, 5, 6, 7, 9};
  uniform_crossover(rng, 0.0, a, b, scratch);
  EXPECT_EQ(a, (Chromosome{0, 1, 9}));
  EXPECT_EQ(b, (Chromosome{0, 5, 6, 7, 9}));
}

}  // namespace
}  // namespace auvplan::paper
