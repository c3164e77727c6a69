// ParamTable: one declaration parses, bounds-checks and lists a planner's parameters.

#include "auvplan/planners/params.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <string>

namespace auvplan {
namespace {

struct Inner {
  double share = 0.25;
  int depth = 3;
};

struct Outer {
  bool on = true;
  std::int64_t count = 10;
  Inner inner;
};

const ParamTable<Inner>& inner_table() {
  static const ParamTable<Inner> t =
      ParamTable<Inner>("inner")
          .real("share", &Inner::share, 0.0, 1.0, "a share")
          .integer("depth", &Inner::depth, 1, 8, "a depth", ParamLevel::Advanced);
  return t;
}

const ParamTable<Outer>& outer_table() {
  static const ParamTable<Outer> t =
      ParamTable<Outer>("outer")
          .boolean("on", &Outer::on, "switch")
          .integer("count", &Outer::count, 0, std::int64_t{1} << 40, "a count")
          .include(
              inner_table(), [](auto& p) -> auto& { return p.inner; })
          .check([](const Outer& p) {
            if (!p.on && p.count > 0) throw PlannerOptionError("outer", "count", "needs on");
          });
  return t;
}

TEST(ParamTable, DefaultsComeFromTheStructAndValuesReachTheirFields) {
  const Outer d = outer_table().parse({});
  EXPECT_TRUE(d.on);
  EXPECT_EQ(d.count, 10);
  EXPECT_DOUBLE_EQ(d.inner.share, 0.25);
  const Outer p = outer_table().parse({{"count", "7"}, {"share", "0.5"}, {"depth", "8"}});
  EXPECT_EQ(p.count, 7);
  EXPECT_DOUBLE_EQ(p.inner.share, 0.5);  // an included table's field, through its accessor
  EXPECT_EQ(p.inner.depth, 8);
}

TEST(ParamTable, BooleansAcceptWordsAndDigits) {
  EXPECT_FALSE(outer_table().parse({{"on", "false"}, {"count", "0"}}).on);
  EXPECT_FALSE(outer_table().parse({{"on", "0"}, {"count", "0"}}).on);
  EXPECT_TRUE(outer_table().parse({{"on", "1"}}).on);
  EXPECT_THROW(outer_table().parse({{"on", "yes"}}), PlannerOptionError);
}

TEST(ParamTable, RefusesUnknownKeysBadTextAndValuesOutOfBounds) {
  try {
    outer_table().parse({{"shares", "0.5"}});
    FAIL() << "an unknown key was accepted";
  } catch (const PlannerOptionError& e) {
    EXPECT_EQ(e.planner(), "outer");
    EXPECT_EQ(e.key(), "shares");
    EXPECT_NE(std::string(e.what()).find("known: count, depth, on, share"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(outer_table().parse({{"share", "1.5"}}), PlannerOptionError);
  EXPECT_THROW(outer_table().parse({{"share", "nan"}}), PlannerOptionError);
  EXPECT_THROW(outer_table().parse({{"depth", "0"}}), PlannerOptionError);
  EXPECT_THROW(outer_table().parse({{"depth", "2.5"}}), PlannerOptionError);
  EXPECT_THROW(outer_table().parse({{"count", "-1"}}), PlannerOptionError);
  // The rule across parameters runs after parsing, whatever the order of the keys.
  EXPECT_THROW(outer_table().parse({{"on", "false"}}), PlannerOptionError);
}

TEST(ParamTable, SpecsListEveryParameterInOrderWithDefaultsAndRanges) {
  const auto specs = outer_table().specs();
  ASSERT_EQ(specs.size(), 4U);
  EXPECT_EQ(specs[0].name, "on");
  EXPECT_EQ(specs[0].default_value, "true");
  EXPECT_EQ(format_range(specs[0]), "true / false");
  EXPECT_EQ(specs[1].name, "count");
  EXPECT_EQ(format_range(specs[1]), "[0, 2^40]");
  EXPECT_EQ(specs[2].name, "share");
  EXPECT_EQ(specs[2].default_value, "0.25");
  EXPECT_EQ(specs[3].name, "depth");
  EXPECT_EQ(specs[3].level, ParamLevel::Advanced);
  EXPECT_EQ(param_markdown_table({specs[3]}),
            "| name | type | default | range | level | description |\n"
            "|---|---|---|---|---|---|\n"
            "| `depth` | int | 3 | [1, 8] | advanced | a depth |\n");
}

}  // namespace
}  // namespace auvplan
