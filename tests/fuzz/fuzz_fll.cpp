// The FLL parser on arbitrary text: a system or a LoadError listing the problems. A system it
// accepts is evaluated at its inputs' bounds, middle and beyond: every output is a finite
// number or the output's default (fuzzylite's `default: nan` when no rule fires).
#include <cmath>
#include <vector>

#include "echelon/controllers/fuzzy.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using echelon::fuzz::Bytes;
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const auto fis = echelon::fuzzy::SugenoSystem::parse(text, "fuzz.fll");
    std::vector<double> in(fis.input_count()), out(fis.output_count());
    for (int probe = 0; probe < 5; ++probe) {
      for (std::size_t i = 0; i < in.size(); ++i) {
        const double lo = fis.input_min(i), hi = fis.input_max(i);
        const double at[] = {lo, hi, 0.5 * (lo + hi), lo - 1.0, hi + 1.0};
        in[i] = at[(probe + i) % 5];
      }
      fis.evaluate(in, out);
      for (double v : out) ECHELON_FUZZ_REQUIRE(std::isfinite(v) || std::isnan(v));
    }
  } catch (const echelon::fuzzy::LoadError&) {
  }
  return 0;
}
