// NetCDF currents: the input bytes become a file that a small lat/lon mission's "currents"
// section names; the load pipeline then runs the environment step on it (variable lookup,
// the region read, sampling along the leg). The file is one per process, rewritten for
// every input, and removed at exit.
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "auvplan/load/load.hpp"
#include "fuzz_common.hpp"

namespace {

struct Scratch {
  std::string nc;
  std::string mission;

  Scratch() {
    const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                      ("auvplan-fuzz-netcdf-" + std::to_string(getpid()));
    std::filesystem::create_directories(dir);
    nc = (dir / "currents.nc").string();
    // Two waypoints inside examples/ocean/casco_current.nc (the seed), one leg each way.
    const nlohmann::json doc = {
        {"format", "auvplan-mission/1"},
        {"vehicle", {{"speed", 1.5}}},
        {"time_available", 3600},
        {"origin", {{"lat", 43.62}, {"lon", -70.22}}},
        {"start", 0},
        {"destination", 1},
        {"waypoints",
         {{{"id", 0}, {"lat", 43.62}, {"lon", -70.2185}, {"depth", 10}},
          {{"id", 1}, {"lat", 43.62119}, {"lon", -70.208999}, {"depth", 20}}}},
        {"edges", {{{"from", 0}, {"to", 1}}}},
        {"currents", {{"type", "netcdf"}, {"file", nc}, {"step", 100}}}};
    mission = doc.dump();
  }
  ~Scratch() {
    std::error_code ec;
    std::filesystem::remove_all(std::filesystem::path(nc).parent_path(), ec);
  }
};

Scratch& scratch() {
  static Scratch s;
  return s;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace auvplan;
  Scratch& s = scratch();
  {
    std::ofstream out(s.nc, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    if (!out) {
      std::perror(s.nc.c_str());
      std::abort();
    }
  }
  fuzz::expect_typed_errors(
      [&] { load_problem_text(s.mission, "fuzz.json", LoadOptions{.mission_json_only = true}); });
  return 0;
}
