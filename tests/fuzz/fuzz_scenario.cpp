// The scenario loader on arbitrary text: it must load it or throw InputError naming the
// problem; anything else (another exception, a crash, a sanitizer report) is a finding. A
// scenario it loads must be one the cores can run: finite, positive periods and durations.
#include <cmath>
#include <string>

#include "echelon/common/error.hpp"
#include "echelon/common/scenario.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = echelon::fuzz::as_file("scenarios/fuzz.yaml", data, size);
  try {
    const echelon::Scenario sc = echelon::load_scenario(path);
    ECHELON_FUZZ_REQUIRE(std::isfinite(sc.run.duration_s) && sc.run.duration_s > 0.0);
    ECHELON_FUZZ_REQUIRE(std::isfinite(sc.run.control_period_s) && sc.run.control_period_s > 0.0);
    ECHELON_FUZZ_REQUIRE(!sc.run.robots.empty());
  } catch (const echelon::InputError& e) {
    // The loader's last net (load_scenario): a YAML error no check named.
    ECHELON_FUZZ_REQUIRE(std::string(e.what()).find(echelon::kUncheckedYaml) == std::string::npos);
  }
  return 0;
}
