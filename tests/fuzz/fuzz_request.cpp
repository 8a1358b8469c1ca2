// The manager's request desk on arbitrary request sequences (command, shape, time, client,
// id), at a sim time that moves on between them. Properties: an accepted switch gives a plan
// the fleet can use (formation::check_plan) from a tick not before now and not after the run's
// end, with an epoch above every earlier one; a request sent again gets the first answer and
// no second plan; nothing throws.
#include <cmath>
#include <map>

#include "echelon/common/scenario.hpp"
#include "fuzz_support.hpp"
#include "request_desk.hpp"

namespace {
const echelon::Scenario& scenario() {
  static const echelon::Scenario sc =
      echelon::load_scenario(ECHELON_SOURCE_DIR "/scenarios/line-to-column.yaml");
  return sc;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace echelon;
  const Scenario& sc = scenario();
  std::vector<std::uint32_t> robots;
  for (const auto& r : sc.run.robots) robots.push_back(r.id);
  std::vector<std::string> shapes;
  for (const auto& [name, s] : sc.shapes) shapes.push_back(name);

  fuzz::Bytes in(data, size);
  manager::RequestDesk desk(sc, 1);
  std::uint32_t last_epoch = 1;
  double now = 0.0;
  std::map<std::pair<std::string, std::uint32_t>, manager::Answer> first;
  while (!in.empty()) {
    manager::Request r;
    const std::uint8_t pick = in.byte();
    r.command = pick % 4 == 0 ? "list" : pick % 4 == 3 ? in.text(16) : "set";
    r.shape = in.byte() % 5 == 0 ? in.text(64) : shapes[in.byte() % shapes.size()];
    r.at_time_s = in.real();
    r.client = in.byte() % 3 == 0 ? in.text(64) : "op";
    r.id = in.byte() % 8;
    now +=
        std::abs(std::fmod(static_cast<double>(in.byte()), 10.0)) * sc.run.control_period_s * 7.0;
    const manager::Answer a = desk.handle(r, now);
    const auto key = std::make_pair(r.client, r.id);
    if (const auto was = first.find(key); was != first.end()) {
      ECHELON_FUZZ_REQUIRE(a.repeated && !a.plan);
      ECHELON_FUZZ_REQUIRE(a.accepted == was->second.accepted && a.reason == was->second.reason);
      continue;
    }
    ECHELON_FUZZ_REQUIRE(!a.repeated && !a.reason.empty());
    first[key] = a;
    if (r.command == "set" && a.accepted) {
      ECHELON_FUZZ_REQUIRE(a.plan.has_value());
      ECHELON_FUZZ_REQUIRE(!formation::check_plan(*a.plan, robots));
      ECHELON_FUZZ_REQUIRE(a.plan->switch_time_s >= now - 1e-9);
      ECHELON_FUZZ_REQUIRE(a.plan->switch_time_s <= sc.run.duration_s);
      ECHELON_FUZZ_REQUIRE(a.plan->epoch > last_epoch && a.epoch == a.plan->epoch);
      last_epoch = a.plan->epoch;
    } else {
      ECHELON_FUZZ_REQUIRE(!a.plan);
    }
  }
  return 0;
}
