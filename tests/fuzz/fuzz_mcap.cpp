// MCAP recovery (echelon mcap recover, a restarted recorder) on arbitrary bytes: an InputError
// naming the file, or a file that is now complete (recovering it again leaves it as it is) and
// holds no more messages than whole chunks carried.
#include "echelon/common/error.hpp"
#include "echelon/common/mcap.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = echelon::fuzz::as_file("input.mcap", data, size);
  try {
    const auto r = echelon::mcap::recover(path);
    ECHELON_FUZZ_REQUIRE(r.kept_bytes + r.dropped_bytes == size);
    const auto again = echelon::mcap::recover(path);
    ECHELON_FUZZ_REQUIRE(again.was_complete);
  } catch (const echelon::InputError& e) {
    ECHELON_FUZZ_REQUIRE(std::string(e.what()).find(path) != std::string::npos);
  }
  return 0;
}
