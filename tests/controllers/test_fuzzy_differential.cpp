// Every shipped FLL file, evaluated by fuzzylite 6.0 and by our engine on 100,000 random inputs
// inside and outside the ranges (and on points within fuzzylite's 1e-6 tolerance of every
// vertex), must agree to 1e-12. So must the test rule bases of tests/controllers/fll/, which
// walk the engine's paths the shipped ones do not: three inputs, the product conjunction,
// negations, rule weights, two outputs and outputs that no rule fires for (NaN in both).
#include <fl/Headers.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <random>
#include <sstream>

#include "echelon/controllers/fuzzy.hpp"

namespace {

namespace fs = std::filesystem;

std::vector<fs::path> shipped_rule_files() {
  std::vector<fs::path> files;
  for (const auto& e : fs::recursive_directory_iterator(ECHELON_CONFIG_DIR))
    if (e.path().extension() == ".fll") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

std::vector<fs::path> test_rule_files() {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(fs::path(ECHELON_TEST_FLL_DIR)))
    if (e.path().extension() == ".fll") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Returns how many outputs were undefined (NaN in both engines).
int expect_agreement(const fs::path& file) {
  const std::string text = read(file);
  const auto ours = echelon::fuzzy::SugenoSystem::parse(text, file.string());
  std::unique_ptr<fl::Engine> theirs(fl::FllImporter().fromString(text));
  std::string status;
  EXPECT_TRUE(theirs->isReady(&status)) << status;
  EXPECT_EQ(theirs->numberOfInputVariables(), ours.input_count());
  EXPECT_EQ(theirs->numberOfOutputVariables(), ours.output_count());
  if (::testing::Test::HasFailure()) return -1;

  // Interesting points: every vertex of every term, and just inside/outside fuzzylite's epsilon.
  std::vector<std::vector<double>> special(ours.input_count());
  for (std::size_t i = 0; i < ours.input_count(); ++i) {
    const fl::InputVariable* v = theirs->getInputVariable(i);
    for (std::size_t t = 0; t < v->numberOfTerms(); ++t) {
      std::istringstream params(v->getTerm(t)->parameters());
      double p;
      while (params >> p)
        if (std::isfinite(p))
          for (double d : {0.0, 4e-7, -4e-7, 1e-6, -1e-6, 1.1e-6, -1.1e-6, 3e-6})
            special[i].push_back(p + d);
    }
  }

  std::mt19937_64 rng(20261215);
  std::vector<double> in(ours.input_count()), out(ours.output_count());
  double worst = 0.0;
  int undefined = 0;
  constexpr int kSamples = 100000;
  for (int n = 0; n < kSamples; ++n) {
    for (std::size_t i = 0; i < in.size(); ++i) {
      const double lo = ours.input_min(i), hi = ours.input_max(i), span = hi - lo;
      if (n % 10 == 9) {  // one sample in ten sits on a special point
        std::uniform_int_distribution<std::size_t> pick(0, special[i].size() - 1);
        in[i] = special[i][pick(rng)];
      } else {  // the range and half a range beyond each end
        in[i] = std::uniform_real_distribution<double>(lo - 0.5 * span, hi + 0.5 * span)(rng);
      }
      theirs->getInputVariable(i)->setValue(in[i]);
    }
    theirs->process();
    ours.evaluate(in, out);
    for (std::size_t o = 0; o < out.size(); ++o) {
      const double expected = theirs->getOutputVariable(o)->getValue();
      if (std::isnan(expected) || std::isnan(out[o])) {
        ++undefined;
        EXPECT_TRUE(std::isnan(expected) && std::isnan(out[o]))
            << "input " << in[0] << " ours " << out[o] << " fuzzylite " << expected;
        continue;
      }
      const double diff = std::abs(out[o] - expected) / std::max(1.0, std::abs(expected));
      worst = std::max(worst, diff);
      EXPECT_LE(diff, 1e-12) << file.filename() << " at input " << in[0]
                             << (in.size() > 1 ? ", " + std::to_string(in[1]) : "")
                             << (in.size() > 2 ? ", " + std::to_string(in[2]) : "");
      if (diff > 1e-12) return undefined;
    }
  }
  ::testing::Test::RecordProperty("worst_relative_difference", std::to_string(worst));
  return undefined;
}

class Differential : public ::testing::TestWithParam<fs::path> {};

TEST_P(Differential, EngineAgreesWithFuzzyliteToOneInATrillion) {
  // Open-ended edge terms: no input, however far out, leaves an output undefined.
  EXPECT_EQ(expect_agreement(GetParam()), 0);
}

INSTANTIATE_TEST_SUITE_P(ShippedRuleBases, Differential, ::testing::ValuesIn(shipped_rule_files()),
                         [](const auto& info) { return info.param.stem().string(); });

class DifferentialPaths : public ::testing::TestWithParam<fs::path> {};

TEST_P(DifferentialPaths, EngineAgreesWithFuzzyliteToOneInATrillion) {
  const bool grid = GetParam().stem() != "general_product";
  EXPECT_EQ(echelon::fuzzy::SugenoSystem::load(GetParam().string()).grid_indexed(), grid);
  const int undefined = expect_agreement(GetParam());
  EXPECT_GE(undefined, 0);
  // Only the general rule base has cells without a rule for its second output.
  if (grid)
    EXPECT_EQ(undefined, 0);
  else
    EXPECT_GT(undefined, 0) << "the test must reach outputs no rule fires for";
}

INSTANTIATE_TEST_SUITE_P(TestRuleBases, DifferentialPaths, ::testing::ValuesIn(test_rule_files()),
                         [](const auto& info) { return info.param.stem().string(); });

}  // namespace
