// The torque file reader (echelon simulate --torque-file) on arbitrary bytes: a schedule or an
// InputError naming file, line and column. A schedule it returns has finite values at strictly
// increasing times (what the open-loop simulator assumes).
#include <cmath>

#include "echelon/common/csv.hpp"
#include "echelon/common/error.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = echelon::fuzz::as_file("torque.csv", data, size);
  try {
    const auto schedule = echelon::csv::read_torque_schedule(path);
    ECHELON_FUZZ_REQUIRE(!schedule.rows.empty());
    for (std::size_t i = 0; i < schedule.rows.size(); ++i) {
      const auto& r = schedule.rows[i];
      ECHELON_FUZZ_REQUIRE(std::isfinite(r.t_s) && std::isfinite(r.torque.left_nm) &&
                           std::isfinite(r.torque.right_nm));
      if (i > 0) ECHELON_FUZZ_REQUIRE(r.t_s > schedule.rows[i - 1].t_s);
    }
    schedule.check();  // must agree: throws std::invalid_argument, a finding here
  } catch (const echelon::InputError&) {
  }
  return 0;
}
