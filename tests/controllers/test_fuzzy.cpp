// The fuzzy engine on its own: inference by hand, load-time checks, no allocation.
#include <gtest/gtest.h>

#include <cmath>

#include "alloc_counter.hpp"
#include "echelon/controllers/fuzzy.hpp"

namespace echelon::fuzzy {
namespace {

const char* kTwoRamps = R"(Engine: two
InputVariable: x
  range: 0 1
  term: lo Ramp 1 0
  term: hi Ramp 0 1
OutputVariable: z
  defuzzifier: WeightedAverage
  term: low Constant -2
  term: high Constant 6
RuleBlock: rules
  conjunction: Minimum
  rule: if x is lo then z is low
  rule: if x is hi then z is high
)";

TEST(Fuzzy, WeightedAverageOfConstantsIsTheLinearBlend) {
  // mu_lo = 1 - x, mu_hi = x: z = ((1 - x)(-2) + x 6) / 1 = -2 + 8 x.
  const auto fis = SugenoSystem::parse(kTwoRamps, "two");
  for (double x : {0.1, 0.25, 0.5, 0.9}) {
    const double in[] = {x};
    EXPECT_NEAR(fis.evaluate(in), -2.0 + 8.0 * x, 1e-15);
  }
  // Ramps are open-ended: beyond the range the edge rule alone fires.
  const double far[] = {40.0};
  EXPECT_EQ(fis.evaluate(far), 6.0);
}

TEST(Fuzzy, MinimumAndProductConjunctions) {
  const std::string base = R"(Engine: grid
InputVariable: a
  range: 0 1
  term: lo Ramp 1 0
  term: hi Ramp 0 1
InputVariable: b
  range: 0 1
  term: lo Ramp 1 0
  term: hi Ramp 0 1
OutputVariable: z
  defuzzifier: WeightedAverage
  term: zero Constant 0
  term: one Constant 1
RuleBlock: r
  conjunction: CONJ
  rule: if a is lo and b is lo then z is zero
  rule: if a is lo and b is hi then z is zero
  rule: if a is hi and b is lo then z is zero
  rule: if a is hi and b is hi then z is one
)";
  auto with = [&](const std::string& conj) {
    std::string t = base;
    t.replace(t.find("CONJ"), 4, conj);
    return SugenoSystem::parse(t, "grid");
  };
  const double in[] = {0.2, 0.6};
  // Minimum: degrees min(.8,.4)=.4, min(.8,.6)=.6, min(.2,.4)=.2, min(.2,.6)=.2 -> .2 / 1.4.
  EXPECT_NEAR(with("Minimum").evaluate(in), 0.2 / 1.4, 1e-15);
  // Product: degrees sum to 1 (separable), so z = a b = 0.12.
  EXPECT_NEAR(with("AlgebraicProduct").evaluate(in), 0.12, 1e-15);
}

TEST(Fuzzy, ReportsEveryProblemWithFileAndLine) {
  const char* broken = R"(Engine: broken
InputVariable: le
  range: 0 1
  term: lo Triangle 0 0.2 0.4
  term: hi Triangle 0.6 0.8 1
InputVariable: y
  range: 0 1
  term: lo Ramp 1 0
  term: hi Ramp 0 1
OutputVariable: z
  defuzzifier: WeightedAverage
  term: a Constant 1
RuleBlock: r
  rule: if le is lo and y is lo then z is a
  rule: if le is mid and y is hi then z is a
  rule: if q is lo then z is a
)";
  try {
    SugenoSystem::parse(broken, "broken.fll");
    FAIL() << "loaded a broken rule base";
  } catch (const LoadError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("broken.fll:2: name 'le' is a keyword or function in fuzzylite"),
              std::string::npos)
        << m;
    EXPECT_NE(m.find("broken.fll:15: input 'le' has no term 'mid'"), std::string::npos) << m;
    EXPECT_NE(m.find("broken.fll:16: unknown input variable 'q'"), std::string::npos) << m;
    // The triangles leave (0.4, 0.6) and everything outside [0, 1] uncovered.
    EXPECT_NE(m.find("input 'le': no term covers 0.4"), std::string::npos) << m;
    EXPECT_NE(m.find("make the edge terms open-ended"), std::string::npos) << m;
    EXPECT_GE(e.problems().size(), 5u);
  }
}

TEST(Fuzzy, ReportsMissingRuleCombinations) {
  const char* grid = R"(Engine: g
InputVariable: a
  range: 0 1
  term: lo Ramp 1 0
  term: hi Ramp 0 1
InputVariable: b
  range: 0 1
  term: lo Ramp 1 0
  term: hi Ramp 0 1
OutputVariable: z
  defuzzifier: WeightedAverage
  term: one Constant 1
RuleBlock: r
  rule: if a is lo and b is lo then z is one
  rule: if a is hi and b is hi then z is one
  rule: if a is hi and b is lo then z is one
)";
  try {
    SugenoSystem::parse(grid, "g.fll");
    FAIL() << "an incomplete grid loaded";
  } catch (const LoadError& e) {
    ASSERT_EQ(e.problems().size(), 1u) << e.what();
    EXPECT_EQ(e.problems()[0].what, "no rule for 'if a is lo and b is hi'");
  }
}

TEST(Fuzzy, RefusesWhatItCannotEvaluate) {
  const char* mamdani = R"(Engine: m
InputVariable: x
  range: 0 1
  term: lo Ramp 1 0
  term: hi Ramp 0 1
OutputVariable: z
  defuzzifier: Centroid 100
  term: a Triangle 0 1 2
RuleBlock: r
  rule: if x is lo or x is hi then z is a
)";
  try {
    SugenoSystem::parse(mamdani, "m.fll");
    FAIL();
  } catch (const LoadError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("m.fll:7: only the WeightedAverage defuzzifier"), std::string::npos) << m;
    EXPECT_NE(m.find("m.fll:8: output terms are 'NAME Constant VALUE'"), std::string::npos) << m;
  }
}

TEST(Fuzzy, ARuleThatEndsInAndIsRefusedNotReadPastItsEnd) {
  // Found by tests/fuzz/fuzz_fll.cpp: the parser read the word after a final 'and'.
  std::string text = kTwoRamps;
  text.replace(text.find("if x is lo then"), 15, "if x is lo and then");
  try {
    SugenoSystem::parse(text, "and.fll");
    FAIL() << "loaded a rule ending in 'and'";
  } catch (const LoadError& e) {
    EXPECT_NE(std::string(e.what()).find("and.fll:12: expected a proposition after 'and'"),
              std::string::npos)
        << e.what();
  }
}

TEST(Fuzzy, EvaluationNeverAllocates) {
  const auto fis = SugenoSystem::load(std::string(ECHELON_CONFIG_DIR) + "/rules/tau_mag.fll");
  double in[] = {0.4, -0.2};
  double out[1];
  const auto before = test::allocation_count();
  for (int i = 0; i < 1000; ++i) {
    in[0] = -3.0 + 0.006 * i;
    fis.evaluate(in, out);
  }
  EXPECT_EQ(test::allocation_count(), before);
  EXPECT_TRUE(std::isfinite(out[0]));
}

}  // namespace
}  // namespace echelon::fuzzy
