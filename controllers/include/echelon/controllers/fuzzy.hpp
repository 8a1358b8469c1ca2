// A zero-order Takagi-Sugeno fuzzy engine that reads fuzzylite's FLL format.
//
// Names resolve to indices once, at load; evaluate() touches flat arrays only, never
// allocates, never looks a name up, never throws. Its arithmetic follows fuzzylite 6.0 to the
// letter, including fuzzylite's tolerant comparisons (two numbers closer than 1e-6 are equal)
// and its rule threshold (a rule whose activation is below 1e-6 does not fire), so the two
// agree to rounding on any input (tests/controllers/test_fuzzy_differential.cpp).
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace echelon::fuzzy {

// fuzzylite's default machine epsilon: the tolerance of its comparisons.
inline constexpr double kMachEps = 1e-6;

enum class TermKind : std::uint8_t { kTriangle, kTrapezoid, kRamp, kGaussian };
enum class Conjunction : std::uint8_t { kMinimum, kProduct };

struct Term {
  TermKind kind;
  std::array<double, 4> p;  // vertices, or start/end, or mean/sigma
  double height;
};

// Outside [lo, hi] a term's membership is exactly 0 (fuzzylite's tolerant comparisons already
// say "outside" there): evaluation skips the term. Infinite for ramps and Gaussians.
struct Support {
  double lo, hi;
};
Support support_of(const Term& term);

// Membership with fuzzylite 6.0's semantics (open-ended edges through -inf/inf vertices or a
// Ramp; note that, like fuzzylite, a triangle just outside a vertex may return a membership of
// order -1e-6).
double membership(const Term& term, double x);

struct LoadProblem {
  std::string source;
  int line;  // 0 when the problem belongs to the whole file
  std::string what;
  std::string to_string() const;
};

// Thrown by SugenoSystem::load with every problem found (file, line, what).
class LoadError : public std::invalid_argument {
 public:
  explicit LoadError(std::vector<LoadProblem> problems);
  const std::vector<LoadProblem>& problems() const { return problems_; }

 private:
  std::vector<LoadProblem> problems_;
};

class SugenoSystem {
 public:
  static constexpr std::size_t kMaxTerms = 64;
  static constexpr std::size_t kMaxOutputs = 4;

  // Parses and checks an FLL text. `source` names it in messages (usually the path).
  static SugenoSystem parse(const std::string& text, const std::string& source);
  static SugenoSystem load(const std::string& path);

  const std::string& name() const { return name_; }
  std::size_t input_count() const { return inputs_.size(); }
  std::size_t output_count() const { return outputs_.size(); }
  const std::string& input_name(std::size_t i) const { return inputs_[i].name; }
  const std::string& output_name(std::size_t i) const { return outputs_[i].name; }
  // Index of a named input/output; throws std::invalid_argument if there is none.
  std::size_t input_index(const std::string& name) const;
  std::size_t output_index(const std::string& name) const;
  double input_min(std::size_t i) const { return inputs_[i].min; }
  double input_max(std::size_t i) const { return inputs_[i].max; }
  std::size_t rule_count() const { return rules_.size(); }
  // Whether evaluation visits only the cells of the active terms (a grid rule base, below).
  bool grid_indexed() const { return !grid_.empty(); }

  // inputs.size() == input_count(), outputs.size() == output_count(). An output no rule fires
  // for takes its `default` (fuzzylite's `default: nan` unless the file says otherwise).
  void evaluate(std::span<const double> inputs, std::span<double> outputs) const noexcept;
  // Single-output convenience.
  double evaluate(std::span<const double> inputs) const noexcept;

 private:
  struct Input {
    std::string name;
    double min, max;
    bool lock_range;
    std::uint16_t first_term, term_count;
  };
  struct Output {
    std::string name;
    double min, max;
    bool lock_range;
    double default_value;
    std::vector<std::string> term_names;
    std::vector<double> term_values;
  };
  struct Rule {
    std::uint16_t first_antecedent, antecedent_count;
    std::uint16_t first_consequent, consequent_count;
    double weight;
  };
  struct Antecedent {
    std::uint16_t term;  // index into terms_ (all inputs' terms, flattened)
    bool negated;
  };
  struct Consequent {
    std::uint16_t output;
    double value;
  };

  std::string name_;
  Conjunction conjunction_ = Conjunction::kMinimum;
  std::vector<Input> inputs_;
  std::vector<Term> terms_;
  std::vector<std::string> term_names_;
  std::vector<Output> outputs_;
  std::vector<Rule> rules_;
  std::vector<Antecedent> antecedents_;
  std::vector<Consequent> consequents_;
  // Grid rule bases (each rule names every input once, without 'not', one rule per cell, and
  // terms no higher than 1) index their rules by cell: a rule can fire only if every one of its
  // terms is at least the threshold, so evaluation visits the few cells whose terms are active
  // instead of every rule. Rules are still summed in file order, so results are unchanged.
  struct GridCell {
    std::uint16_t rule;    // rule index + 1; 0: no rule in this cell
    std::uint16_t output;  // of the rule's first consequent
    double weight, value;
    bool single;  // one consequent: accumulate from the cell without touching the rule
  };
  std::vector<GridCell> grid_;  // empty if the rule base is not a grid
  void build_grid();
  void fire(const Rule& rule, const double* mu, double* sum, double* weights) const noexcept;
  void evaluate_grid(const double* mu, const std::uint16_t (*active)[kMaxTerms],
                     const std::size_t* count, double* sum, double* weights) const noexcept;
  // What evaluate() reads, packed together (the named structs above carry strings).
  struct HotInput {
    double min, max;
    std::uint16_t first_term, term_count;
    bool lock_range;
  };
  struct HotTerm {
    Support support;
    Term term;
  };
  std::vector<HotInput> hot_inputs_;
  std::vector<HotTerm> hot_terms_;

  friend class FllParser;
};

}  // namespace echelon::fuzzy
