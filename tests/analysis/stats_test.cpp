// Gap arithmetic and the aggregates of benchmark reports.

#include "auvplan/analysis/stats.hpp"

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cmath>
#include <vector>

namespace auvplan {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(Gap, HandComputedValues) {
  EXPECT_DOUBLE_EQ(relative_gap(200.0, 190.0), 0.05);
  EXPECT_DOUBLE_EQ(relative_gap(200.0, 210.0), -0.05);  // a new best
  EXPECT_EQ(relative_gap(5039.0, 5039.0), 0.0);
  EXPECT_DOUBLE_EQ(relative_gap(5039.0, 4990.0), 49.0 / 5039.0);
  EXPECT_DOUBLE_EQ(relative_gap(10.0, 0.0), 1.0);  // no feasible route: 100 %
  EXPECT_TRUE(std::isnan(relative_gap(0.0, 0.0)));
  EXPECT_TRUE(std::isnan(relative_gap(-1.0, 3.0)));
  EXPECT_TRUE(std::isnan(relative_gap(kNaN, 3.0)));
  EXPECT_TRUE(std::isnan(relative_gap(3.0, kNaN)));
}

TEST(Gap, HitsAllowOnlyRoundOff) {
  EXPECT_TRUE(is_hit(0.0));
  EXPECT_TRUE(is_hit(-0.01));
  EXPECT_TRUE(is_hit(1e-9));
  EXPECT_FALSE(is_hit(1e-8));
  EXPECT_FALSE(is_hit(kNaN));
  // A sum of scores that differs from the reference only by round-off is a hit.
  EXPECT_TRUE(is_hit(relative_gap(0.3, 0.1 + 0.2)));
}

TEST(Aggregates, HandComputedValues) {
  const std::vector<double> v = {3.0, 1.0, 4.0, 1.0, 5.0};
  EXPECT_DOUBLE_EQ(mean_of(v), 14.0 / 5.0);
  EXPECT_EQ(median_of(v), 3.0);
  EXPECT_EQ(max_of(v), 5.0);
  EXPECT_EQ(min_of(v), 1.0);
  const std::vector<double> even = {0.4, 0.1, 0.3, 0.2};
  EXPECT_DOUBLE_EQ(median_of(even), 0.25);
  EXPECT_EQ(median_of(std::vector<double>{7.0}), 7.0);
}

TEST(Aggregates, SkipNaNAndReportNaNWhenEmpty) {
  const std::vector<double> v = {kNaN, 2.0, kNaN, 4.0};
  EXPECT_EQ(mean_of(v), 3.0);
  EXPECT_EQ(median_of(v), 3.0);
  EXPECT_EQ(max_of(v), 4.0);
  EXPECT_EQ(min_of(v), 2.0);
  const std::vector<double> none = {kNaN};
  EXPECT_TRUE(std::isnan(mean_of(none)));
  EXPECT_TRUE(std::isnan(median_of(none)));
  EXPECT_TRUE(std::isnan(max_of(std::vector<double>{})));
  EXPECT_TRUE(std::isnan(min_of(std::vector<double>{})));
}

RC_GTEST_PROP(Aggregates, MeanAndMedianLieBetweenMinAndMax, (std::vector<int> raw)) {
  RC_PRE(!raw.empty());
  std::vector<double> v(raw.begin(), raw.end());
  const double lo = min_of(v);
  const double hi = max_of(v);
  RC_ASSERT(lo <= median_of(v));
  RC_ASSERT(median_of(v) <= hi);
  RC_ASSERT(lo <= mean_of(v) + 1e-9 * (1.0 + std::abs(lo)));
  RC_ASSERT(mean_of(v) <= hi + 1e-9 * (1.0 + std::abs(hi)));
  // Half the values are at most the median, half at least.
  const double m = median_of(v);
  std::size_t below = 0;
  std::size_t over = 0;
  for (const double x : v) {
    below += x <= m ? 1 : 0;
    over += x >= m ? 1 : 0;
  }
  RC_ASSERT(2 * below >= v.size());
  RC_ASSERT(2 * over >= v.size());
}

}  // namespace
}  // namespace auvplan
