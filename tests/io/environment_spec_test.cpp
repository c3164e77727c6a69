// The environment sections of auvplan-mission/1, read once into the typed EnvironmentSpec:
// every key lands in its field, absent optional keys stay absent (so the writer writes the
// sections back as they were read), the sections' checks name their JSON paths, and a
// reader told to refuse files does so before any other check of the sections.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "auvplan/io/mission_json.hpp"
#include "auvplan/model/errors.hpp"

namespace auvplan {
namespace {

using nlohmann::json;

json mission(bool with_origin) {
  json doc = {{"format", "auvplan-mission/1"},
              {"vehicle", {{"speed", 1.5}}},
              {"time_available", 1000},
              {"start", "a"},
              {"destination", "b"},
              {"waypoints", {{{"id", "a"}, {"x", 0}, {"y", 0}}, {{"id", "b"}, {"x", 3}, {"y", 4}}}},
              {"edges", {{{"from", "a"}, {"to", "b"}}}}};
  if (with_origin) doc["origin"] = {{"lat", 43.6}, {"lon", -70.2}};
  return doc;
}

MissionSpec read(const json& doc, MissionReadOptions options = {}) {
  return mission_spec_from_text(doc.dump(), "env.json", options);
}

// The InputError reading `doc` throws, as "path: problem", or "<accepted>".
std::string error_of(const json& doc, MissionReadOptions options = {}) {
  try {
    read(doc, options);
  } catch (const InputError& e) {
    const std::string prefix = "env.json: " + e.path() + ": ";
    const std::string what = e.what();
    EXPECT_EQ(what.rfind(prefix, 0), 0u) << what;
    return e.path() + ": " + what.substr(prefix.size());
  }
  return "<accepted>";
}

TEST(EnvironmentSpec, AMissionWithoutSectionsHasNone) {
  const MissionSpec s = read(mission(false));
  EXPECT_TRUE(s.environment.empty());
  EXPECT_STREQ(s.environment.first_section(), "");
  const json back = mission_spec_to_json(s);
  for (const char* key : {"currents", "no_go_zones", "bathymetry", "energy"}) {
    EXPECT_FALSE(back.contains(key)) << key;
  }
}

TEST(EnvironmentSpec, EveryKeyLandsInItsField) {
  json doc = mission(true);
  doc["currents"] = {{"type", "netcdf"},
                     {"file", "c.nc"},
                     {"u", "uo"},
                     {"depth_interpolation", "nearest"},
                     {"step", 50}};
  doc["no_go_zones"] = {
      {{"name", "wreck"},
       {"polygon", {{{"x", 0}, {"y", 0}}, {{"x", 1}, {"y", 0}}, {{"x", 1}, {"y", 1}}}},
       {"min_depth", 5},
       {"max_depth", 20}},
      {{"polygon",
        {{{"lat", 43.6}, {"lon", -70.2}},
         {{"lat", 43.7}, {"lon", -70.2}},
         {{"lat", 43.7}, {"lon", -70.1}}}}}};
  doc["bathymetry"] = {{"file", "b.nc"}, {"min_altitude", 3}};
  const json table =
      json::array({json{{"speed", 1}, {"power_w", 10}}, json{{"speed", 2}, {"power_w", 40}}});
  doc["energy"] = {{"battery_wh", 500}, {"propulsion", {{"table", table}}}};
  const EnvironmentSpec e = read(doc).environment;
  EXPECT_STREQ(e.first_section(), "bathymetry");

  ASSERT_TRUE(e.currents);
  EXPECT_EQ(e.currents->type, CurrentsSpec::Type::Netcdf);
  EXPECT_EQ(e.currents->file, "c.nc");  // as written: src/env resolves it
  EXPECT_EQ(e.currents->u, "uo");
  EXPECT_FALSE(e.currents->v);  // looked up in the file by src/env
  EXPECT_EQ(e.currents->depth_interpolation, DepthInterpolation::Nearest);
  EXPECT_EQ(e.currents->step, 50.0);

  ASSERT_TRUE(e.no_go_zones);
  ASSERT_EQ(e.no_go_zones->size(), 2u);
  const NoGoZoneSpec& wreck = (*e.no_go_zones)[0];
  EXPECT_EQ(wreck.name, "wreck");
  ASSERT_EQ(wreck.polygon.size(), 3u);
  EXPECT_FALSE(wreck.polygon[2].geo);
  EXPECT_EQ(wreck.polygon[2].x, 1.0);
  EXPECT_EQ(wreck.polygon[2].y, 1.0);
  EXPECT_EQ(wreck.min_depth, 5.0);
  EXPECT_EQ(wreck.max_depth, 20.0);
  const NoGoZoneSpec& geo = (*e.no_go_zones)[1];
  EXPECT_FALSE(geo.name);
  EXPECT_FALSE(geo.min_depth);
  EXPECT_FALSE(geo.max_depth);
  EXPECT_TRUE(geo.polygon[1].geo);
  EXPECT_EQ(geo.polygon[1].lat, 43.7);
  EXPECT_EQ(geo.polygon[1].lon, -70.2);

  ASSERT_TRUE(e.bathymetry);
  EXPECT_EQ(e.bathymetry->file, "b.nc");
  EXPECT_FALSE(e.bathymetry->variable);
  EXPECT_EQ(e.bathymetry->min_altitude, 3.0);
  EXPECT_FALSE(e.bathymetry->step);

  ASSERT_TRUE(e.energy);
  EXPECT_EQ(e.energy->battery_wh, 500.0);
  EXPECT_FALSE(e.energy->hotel_w);
  EXPECT_FALSE(e.energy->k);
  ASSERT_EQ(e.energy->table.size(), 2u);
  EXPECT_EQ(e.energy->table[1], (std::pair<double, double>{2.0, 40.0}));
}

TEST(EnvironmentSpec, SectionsAreWrittenBackAsTheyWereRead) {
  json doc = mission(true);
  doc["currents"] = {{"type", "uniform"}, {"east", 0.25}, {"north", -0.5}};
  doc["no_go_zones"] = json::array();  // given but empty: still given
  doc["bathymetry"] = {
      {"file", "b.nc"}, {"variable", "elevation"}, {"min_altitude", 3}, {"step", 25}};
  doc["energy"] = {{"battery_wh", 500}, {"hotel_w", 12}, {"propulsion", {{"k", 3.5}}}};
  const MissionSpec s = read(doc);
  EXPECT_FALSE(s.environment.currents->step);
  const json back = mission_spec_to_json(s);
  for (const char* key : {"currents", "no_go_zones", "bathymetry", "energy"}) {
    EXPECT_EQ(back.at(key), doc.at(key)) << key;
  }
  // And read again, the same spec.
  EXPECT_EQ(mission_spec_to_json(read(back)), back);
}

TEST(EnvironmentSpec, TheReaderChecksTheSectionsWithTheirPaths) {
  json doc = mission(false);
  doc["currents"] = json::parse(R"({"type": "uniform", "east": 0.25, "north": 0, "step": 1e-5})");
  EXPECT_EQ(error_of(doc), "$.currents.step: must be between 1 and 100000 metres, got 1e-05");
  doc["currents"] = json::parse(R"({"type": "netcdf", "file": "c.nc"})");
  EXPECT_EQ(error_of(doc),
            "$.currents: a gridded current needs the mission origin {\"lat\": .., \"lon\": ..}");
  doc.erase("currents");
  doc["no_go_zones"] = json::parse(R"([{"polygon": [{"x": 0, "y": 0}, {"lat": 1, "lon": 1},
                                                    {"x": 1, "y": 1}]}])");
  EXPECT_EQ(error_of(doc),
            "$.no_go_zones[0].polygon[1]: a zone in lat/lon needs the mission origin {\"lat\": "
            ".., \"lon\": ..}");
  doc["no_go_zones"] = json::parse(R"([{"polygon": [{"x": 0, "y": 0}, {"x": 1, "y": 0},
                                                    {"x": 1, "y": 1}],
                                        "min_depth": 9, "max_depth": 2}])");
  EXPECT_EQ(error_of(doc), "$.no_go_zones[0].max_depth: must be >= min_depth (9), got 2");
  doc.erase("no_go_zones");
  doc["energy"] = json::parse(R"({"battery_wh": 500, "propulsion": {"k": 1, "table": []}})");
  EXPECT_EQ(error_of(doc).rfind("$.energy.propulsion.table: unknown key", 0), 0u);
}

TEST(EnvironmentSpec, StructureErrorsComeBeforeTheSections) {
  json doc = mission(false);
  doc["currents"] = {{"type", "sideways"}};
  doc["edges"][0]["from"] = 1.5;
  EXPECT_EQ(error_of(doc).rfind("$.edges[0].from: ", 0), 0u);
}

TEST(EnvironmentSpec, AReaderToldToRefuseFilesRefusesThemFirst) {
  json doc = mission(false);
  doc["bathymetry"] = {{"file", "/etc/passwd"}};  // no origin, no min_altitude either
  EXPECT_EQ(error_of(doc).rfind("$.bathymetry: a bathymetry grid needs the mission origin", 0), 0u);
  const std::string refused = error_of(doc, {.refuse_files = true});
  EXPECT_EQ(refused.rfind("$.bathymetry.file: the service reads no files", 0), 0u) << refused;
  doc.erase("bathymetry");
  doc["currents"] = {{"type", "uniform"}, {"east", 0}, {"north", 0}};
  EXPECT_EQ(error_of(doc, {.refuse_files = true}), "<accepted>");
}

}  // namespace
}  // namespace auvplan
