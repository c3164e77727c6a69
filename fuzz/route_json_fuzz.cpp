// The auvplan-route/1 reader against a fixed mission (tests/data/good/small.json, loaded
// once), then the leg check `export` and `plot` run on the route it returns.
#include "auvplan/io/mission_json.hpp"
#include "auvplan/io/route_json.hpp"
#include "auvplan/load/load.hpp"
#include "fuzz_common.hpp"

namespace {

const auvplan::Mission& small_mission() {
  static const auvplan::Mission mission =
      auvplan::load_problem(AUVPLAN_TEST_DATA "/good/small.json");
  return mission;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace auvplan;
  const Mission& mission = small_mission();
  const std::string text = fuzz::as_text(data, size);
  fuzz::expect_typed_errors([&] {
    const Route route = route_from_json(parse_json_text(text, "fuzz.json"), mission, "fuzz.json");
    check_route_legs(route, mission, "fuzz.json");
  });
  return 0;
}
