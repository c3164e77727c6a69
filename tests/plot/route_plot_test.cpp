#include "auvplan/plot/route_plot.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "export/export_fixtures.hpp"
#include "export/xml_check.hpp"

namespace auvplan {
namespace {

std::vector<test::XmlElement> in_group(const std::vector<test::XmlElement>& all,
                                       const std::string& group_id, const std::string& name) {
  // Elements named `name` whose nearest enclosing <g> has id `group_id`: found by walking
  // the document order and tracking which g's are open is overkill here; the groups are
  // flat, so an element belongs to the last <g id> started before it at its depth.
  std::vector<test::XmlElement> out;
  std::string current;
  std::size_t depth = 0;
  for (const auto& e : all) {
    if (e.name == "g" && e.attributes.count("id") != 0) {
      current = e.attributes.at("id");
      depth = e.ancestors.size() + 1;
    } else if (e.name == name && current == group_id && e.ancestors.size() == depth &&
               e.ancestors.back() == "g") {
      out.push_back(e);
    }
  }
  return out;
}

TEST(RoutePlot, SvgHasEveryPanel) {
  const Mission m = test::make_mission(test::geo_mission_json());
  PlotOptions options;
  options.convergence = {-1.0, -3.0, -3.0, -5.0};
  const std::string svg = plot_route_svg(m, test::square_route(), options);
  const auto all = test::parse_xml(svg);
  ASSERT_EQ(all.front().name, "svg");
  EXPECT_EQ(all.front().attributes.at("xmlns"), "http://www.w3.org/2000/svg");
  std::set<std::string> ids;
  for (const auto& e : all) {
    if (e.attributes.count("id") != 0) ids.insert(e.attributes.at("id"));
  }
  for (const char* id : {"top-view", "edges", "route", "waypoints", "currents", "no-go-zones",
                         "depth-profile", "timeline", "time-available", "convergence", "title"}) {
    EXPECT_EQ(ids.count(id), 1U) << id;
  }
  EXPECT_EQ(in_group(all, "route", "line").size(), 4U);  // one per leg
  EXPECT_EQ(in_group(all, "edges", "line").size(), 4U);
  EXPECT_EQ(in_group(all, "waypoints", "circle").size(), 4U);
  EXPECT_EQ(in_group(all, "no-go-zones", "polygon").size(), 1U);
  EXPECT_GT(in_group(all, "currents", "line").size(), 10U);  // a uniform field: arrows everywhere
  // Legs are shaded by weight: the heaviest (w = 3, 3 -> 0) differs from a transit leg.
  const auto legs = in_group(all, "route", "line");
  EXPECT_EQ(legs[3].attributes.at("data-weight"), "3");
  EXPECT_NE(legs[3].attributes.at("stroke"), legs[2].attributes.at("stroke"));
  // Timeline: 3 task legs + 1 transit + the hold at waypoint 1.
  int task = 0;
  int transit = 0;
  int hold = 0;
  for (const auto& e : in_group(all, "timeline", "rect")) {
    const auto& c = e.attributes.at("class");
    task += c == "task" ? 1 : 0;
    transit += c == "transit" ? 1 : 0;
    hold += c == "hold" ? 1 : 0;
  }
  EXPECT_EQ(task, 3);
  EXPECT_EQ(transit, 1);
  EXPECT_EQ(hold, 1);
  const auto curve = in_group(all, "convergence", "polyline");
  ASSERT_EQ(curve.size(), 1U);
  EXPECT_EQ(std::count(curve[0].attributes.at("points").begin(),
                       curve[0].attributes.at("points").end(), ','),
            5);  // 4 points plus the repeated last one
}

TEST(RoutePlot, WithoutCurrentOrConvergence) {
  auto doc = test::geo_mission_json();
  doc.erase("currents");
  const Mission m = test::make_mission(doc);
  const auto all = test::parse_xml(plot_route_svg(m, test::square_route()));
  EXPECT_TRUE(in_group(all, "currents", "line").empty());
  EXPECT_TRUE(in_group(all, "convergence", "polyline").empty());
  bool said = false;
  for (const auto& e : in_group(all, "convergence", "text")) {
    said = said || e.text.find("no convergence data") != std::string::npos;
  }
  EXPECT_TRUE(said);
}

}  // namespace
}  // namespace auvplan
