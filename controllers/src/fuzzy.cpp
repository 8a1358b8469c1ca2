// The engine: memberships with fuzzylite 6.0's semantics and the evaluation of a parsed system
// (fll_parser.cpp reads and checks the FLL text).
#include "echelon/controllers/fuzzy.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace echelon::fuzzy {

namespace {

// fuzzylite's Op::isEq / isLt / isGt / isLE / isGE (finite arguments).
inline bool eq(double a, double b) { return a == b || std::abs(a - b) < kMachEps; }
inline bool lt(double a, double b) { return !eq(a, b) && a < b; }
inline bool gt(double a, double b) { return !eq(a, b) && a > b; }
inline bool le(double a, double b) { return eq(a, b) || a < b; }
inline bool ge(double a, double b) { return eq(a, b) || a > b; }

constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace

namespace {

// The membership of fuzzylite 6.0's terms, kept in this translation unit so that evaluate()
// inlines it.
[[gnu::always_inline]] inline double membership_of(const Term& t, double x) {
  if (std::isnan(x)) return std::numeric_limits<double>::quiet_NaN();
  const double h = t.height;
  const auto& p = t.p;
  switch (t.kind) {
    case TermKind::kTriangle: {
      const double a = p[0], b = p[1], c = p[2];
      // Clear of every vertex by ten epsilons, the tolerant comparisons below cannot differ
      // from plain ones: take the slope at once.
      constexpr double m = 1e-5;
      if (x > a + m && x < b - m) return h * (x - a) / (b - a);
      if (x > b + m && x < c - m) return h * (c - x) / (c - b);
      if (lt(x, a) || gt(x, c)) return h * 0.0;
      if (eq(x, b)) return h * 1.0;
      if (lt(x, b)) return a == -kInf ? h * 1.0 : h * (x - a) / (b - a);
      return c == kInf ? h * 1.0 : h * (c - x) / (c - b);
    }
    case TermKind::kTrapezoid: {
      const double a = p[0], b = p[1], c = p[2], d = p[3];
      constexpr double m = 1e-5;  // as for the triangle: clear of the vertices
      if (x > b + m && x < c - m) return h * 1.0;
      if (x < b - m && x > a + m)
        return a == -kInf ? h * 1.0 : h * std::min(1.0, (x - a) / (b - a));
      if (x > c + m && x < d - m) return d == kInf ? h * 1.0 : h * (d - x) / (d - c);
      if (lt(x, a) || gt(x, d)) return h * 0.0;
      if (lt(x, b)) return a == -kInf ? h * 1.0 : h * std::min(1.0, (x - a) / (b - a));
      if (le(x, c)) return h * 1.0;
      if (lt(x, d)) return d == kInf ? h * 1.0 : h * (d - x) / (d - c);
      return d == kInf ? h * 1.0 : h * 0.0;
    }
    case TermKind::kRamp: {
      const double start = p[0], end = p[1];
      if (eq(start, end)) return h * 0.0;
      if (lt(start, end)) {
        if (le(x, start)) return h * 0.0;
        if (ge(x, end)) return h * 1.0;
        return h * (x - start) / (end - start);
      }
      if (ge(x, start)) return h * 0.0;
      if (le(x, end)) return h * 1.0;
      return h * (start - x) / (start - end);
    }
    case TermKind::kGaussian: {
      const double mean = p[0], sigma = p[1];
      return h * std::exp((-(x - mean) * (x - mean)) / (2.0 * sigma * sigma));
    }
  }
  return 0.0;
}

}  // namespace

double membership(const Term& t, double x) { return membership_of(t, x); }

Support support_of(const Term& t) {
  // 1e-5 is ten times fuzzylite's epsilon: beyond it lt(x, a) / gt(x, d) hold for certain.
  constexpr double kMargin = 1e-5;
  switch (t.kind) {
    case TermKind::kTriangle:
      return {t.p[0] - kMargin, t.p[2] + kMargin};
    case TermKind::kTrapezoid:
      return {t.p[0] - kMargin, t.p[3] + kMargin};
    case TermKind::kRamp:
    case TermKind::kGaussian:
      break;
  }
  return {-kInf, kInf};
}

std::size_t SugenoSystem::input_index(const std::string& name) const {
  for (std::size_t i = 0; i < inputs_.size(); ++i)
    if (inputs_[i].name == name) return i;
  throw std::invalid_argument("fuzzy system '" + name_ + "' has no input '" + name + "'");
}

std::size_t SugenoSystem::output_index(const std::string& name) const {
  for (std::size_t i = 0; i < outputs_.size(); ++i)
    if (outputs_[i].name == name) return i;
  throw std::invalid_argument("fuzzy system '" + name_ + "' has no output '" + name + "'");
}

// ---------------------------------------------------------------------------------------------
// Evaluation: what fuzzylite's Engine::process does for this class of systems, in the same
// order of operations (so the sums round the same way).

[[gnu::always_inline]] inline void SugenoSystem::fire(const Rule& rule, const double* mu,
                                                      double* sum, double* weights) const noexcept {
  double degree = 0.0;
  for (std::uint16_t a = 0; a < rule.antecedent_count; ++a) {
    const Antecedent& ant = antecedents_[rule.first_antecedent + a];
    const double m = ant.negated ? 1.0 - mu[ant.term] : mu[ant.term];
    if (a == 0)
      degree = m;
    else if (conjunction_ == Conjunction::kMinimum)
      degree = m < degree ? m : degree;
    else
      degree = degree * m;
  }
  degree = rule.weight * degree;
  if (!gt(degree, 0.0)) return;  // fuzzylite triggers a rule only above its epsilon
  for (std::uint16_t c = 0; c < rule.consequent_count; ++c) {
    const Consequent& con = consequents_[rule.first_consequent + c];
    sum[con.output] += degree * con.value;
    weights[con.output] += degree;
  }
}

void SugenoSystem::evaluate(std::span<const double> inputs,
                            std::span<double> outputs) const noexcept {
  double mu[kMaxTerms];
  std::uint16_t active[3][kMaxTerms];  // positive terms per input (grid rule bases)
  std::size_t count[3] = {0, 0, 0};
  const bool grid = !grid_.empty();
  for (std::size_t i = 0; i < hot_inputs_.size(); ++i) {
    const HotInput& in = hot_inputs_[i];
    double x = inputs[i];
    if (in.lock_range) x = std::clamp(x, in.min, in.max);
    for (std::uint16_t k = 0; k < in.term_count; ++k) {
      const HotTerm& t = hot_terms_[in.first_term + k];
      const double m = (x < t.support.lo || x > t.support.hi) ? 0.0 : membership_of(t.term, x);
      mu[in.first_term + k] = m;
      if (grid && m > 0.0) active[i][count[i]++] = k;
    }
  }
  double sum[kMaxOutputs] = {};
  double weights[kMaxOutputs] = {};
  if (grid) {
    evaluate_grid(mu, active, count, sum, weights);
  } else {
    for (const Rule& rule : rules_) fire(rule, mu, sum, weights);
  }
  for (std::size_t o = 0; o < outputs_.size(); ++o) {
    const Output& out = outputs_[o];
    double value = weights[o] > 0.0 ? sum[o] / weights[o] : out.default_value;
    if (out.lock_range && !std::isnan(value)) value = std::clamp(value, out.min, out.max);
    outputs[o] = value;
  }
}

void SugenoSystem::build_grid() {
  grid_.clear();
  const std::size_t n = inputs_.size();
  if (n == 0 || n > 3) return;
  std::size_t cells = 1;
  for (const Input& in : inputs_) cells *= in.term_count;
  if (cells == 0 || cells > 4096 || rules_.size() >= 65535) return;
  for (const Term& t : terms_)
    if (!(t.height <= 1.0)) return;
  std::vector<GridCell> grid(cells, GridCell{0, 0, 0.0, 0.0, false});
  for (std::size_t r = 0; r < rules_.size(); ++r) {
    const Rule& rule = rules_[r];
    if (rule.antecedent_count != n) return;
    std::size_t cell = 0;
    std::vector<bool> seen(n, false);
    std::size_t stride = 1;
    std::vector<std::size_t> local(n, 0);
    for (std::uint16_t a = 0; a < rule.antecedent_count; ++a) {
      const Antecedent& ant = antecedents_[rule.first_antecedent + a];
      if (ant.negated) return;
      for (std::size_t i = 0; i < n; ++i) {
        const Input& in = inputs_[i];
        if (ant.term >= in.first_term && ant.term < in.first_term + in.term_count) {
          if (seen[i]) return;
          seen[i] = true;
          local[i] = ant.term - in.first_term;
        }
      }
    }
    for (std::size_t i = n; i-- > 0;) {
      cell += local[i] * stride;
      stride *= inputs_[i].term_count;
    }
    if (grid[cell].rule != 0) return;  // two rules in one cell: keep the general path
    const Consequent& first = consequents_[rule.first_consequent];
    grid[cell] = {static_cast<std::uint16_t>(r + 1), first.output, rule.weight, first.value,
                  rule.consequent_count == 1};
  }
  grid_ = std::move(grid);
}

void SugenoSystem::evaluate_grid(const double* mu, const std::uint16_t (*active)[kMaxTerms],
                                 const std::size_t* count, double* sum,
                                 double* weights) const noexcept {
  // A rule fires only when weight * conjunction >= 1e-6 with weight <= 1, so each of its
  // memberships is then positive: the cells of the positive terms hold every rule that fires.
  const std::size_t n = hot_inputs_.size();
  std::size_t cells = 1;
  for (std::size_t i = 0; i < n; ++i) {
    if (count[i] == 0) return;
    cells *= count[i];
  }
  constexpr std::size_t kMaxCells = 64;
  if (cells > kMaxCells) {  // wide terms (Gaussians): visiting every rule is as cheap
    for (const Rule& rule : rules_) fire(rule, mu, sum, weights);
    return;
  }
  // The rules of the active cells, with their activation, in file order. With the minimum
  // conjunction the activation is the smallest active membership of the cell (min is exact,
  // so the order of the antecedents does not matter); the product goes through fire(), which
  // multiplies in the rule's own order.
  std::uint16_t fired[kMaxCells];  // cell indices
  double degree[kMaxCells];
  std::size_t nfired = 0;
  const bool minimum = conjunction_ == Conjunction::kMinimum;
  auto visit = [&](std::size_t cell, double m) {
    const GridCell& g = grid_[cell];
    if (g.rule == 0) return;
    const double d = g.weight * m;
    if (minimum && !gt(d, 0.0)) return;
    fired[nfired] = static_cast<std::uint16_t>(cell);
    degree[nfired++] = d;
  };
  if (n == 1) {
    const std::uint16_t f0 = hot_inputs_[0].first_term;
    for (std::size_t a = 0; a < count[0]; ++a) visit(active[0][a], mu[f0 + active[0][a]]);
  } else if (n == 2) {
    const std::uint16_t f0 = hot_inputs_[0].first_term, f1 = hot_inputs_[1].first_term;
    const std::size_t width = hot_inputs_[1].term_count;
    for (std::size_t a = 0; a < count[0]; ++a) {
      const double ma = mu[f0 + active[0][a]];
      for (std::size_t b = 0; b < count[1]; ++b) {
        const double mb = mu[f1 + active[1][b]];
        visit(active[0][a] * width + active[1][b], mb < ma ? mb : ma);
      }
    }
  } else {
    std::size_t idx[3] = {0, 0, 0};
    while (true) {
      std::size_t cell = 0;
      double m = 1.0;
      for (std::size_t i = 0; i < n; ++i) {
        const std::uint16_t t = active[i][idx[i]];
        cell = cell * hot_inputs_[i].term_count + t;
        const double mt = mu[hot_inputs_[i].first_term + t];
        m = mt < m ? mt : m;
      }
      visit(cell, m);
      std::size_t i = n;
      while (i-- > 0) {
        if (++idx[i] < count[i]) break;
        idx[i] = 0;
      }
      if (i == static_cast<std::size_t>(-1)) break;
    }
  }
  // Rules are summed in file order. Cells come in grid order, which for a tabulated rule
  // base is already (nearly) file order: an insertion sort is linear then.
  for (std::size_t k = 1; k < nfired; ++k)
    for (std::size_t j = k; j > 0 && grid_[fired[j - 1]].rule > grid_[fired[j]].rule; --j) {
      std::swap(fired[j - 1], fired[j]);
      std::swap(degree[j - 1], degree[j]);
    }
  for (std::size_t k = 0; k < nfired; ++k) {
    const GridCell& g = grid_[fired[k]];
    if (minimum && g.single) {
      sum[g.output] += degree[k] * g.value;
      weights[g.output] += degree[k];
      continue;
    }
    const Rule& rule = rules_[g.rule - 1];
    if (!minimum) {
      fire(rule, mu, sum, weights);
      continue;
    }
    for (std::uint16_t c = 0; c < rule.consequent_count; ++c) {
      const Consequent& con = consequents_[rule.first_consequent + c];
      sum[con.output] += degree[k] * con.value;
      weights[con.output] += degree[k];
    }
  }
}

double SugenoSystem::evaluate(std::span<const double> inputs) const noexcept {
  double out[kMaxOutputs];
  evaluate(inputs, std::span<double>(out, outputs_.size()));
  return out[0];
}

}  // namespace echelon::fuzzy
