// The FLL reader: fuzzylite's FLL text to a SugenoSystem, with every problem found named by
// file and line (LoadError); and the checks that the rule base is usable (every input's range
// covered by a term, a grid rule base complete). The engine is fuzzy.cpp.
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "echelon/controllers/fuzzy.hpp"

namespace echelon::fuzzy {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

std::string LoadProblem::to_string() const {
  return line > 0 ? source + ":" + std::to_string(line) + ": " + what : source + ": " + what;
}

namespace {
std::string join_problems(const std::vector<LoadProblem>& problems) {
  std::string out = std::to_string(problems.size()) + " problem(s) in the rule base:";
  for (const auto& p : problems) out += "\n  " + p.to_string();
  return out;
}
}  // namespace

LoadError::LoadError(std::vector<LoadProblem> problems)
    : std::invalid_argument(join_problems(problems)), problems_(std::move(problems)) {}

class FllParser {
 public:
  FllParser(const std::string& text, std::string source)
      : text_(text), source_(std::move(source)) {}

  SugenoSystem run() {
    std::istringstream in(text_);
    std::string raw;
    int number = 0;
    while (std::getline(in, raw)) {
      ++number;
      line_ = number;
      std::string line = raw.substr(0, raw.find('#'));
      trim(line);
      if (line.empty()) continue;
      const auto colon = line.find(':');
      if (colon == std::string::npos) {
        problem("expected 'key: value', found '" + line + "'");
        continue;
      }
      std::string key = line.substr(0, colon);
      std::string value = line.substr(colon + 1);
      trim(key);
      trim(value);
      handle(key, value);
    }
    finish();
    if (!problems_.empty()) throw LoadError(problems_);
    return std::move(sys_);
  }

 private:
  enum class Section { kNone, kEngine, kInput, kOutput, kRuleBlock };

  struct PendingRule {
    int line;
    std::string text;
  };

  static void trim(std::string& s) {
    const auto first = s.find_first_not_of(" \t\r");
    const auto last = s.find_last_not_of(" \t\r");
    s = first == std::string::npos ? "" : s.substr(first, last - first + 1);
  }

  static std::vector<std::string> words(const std::string& s) {
    std::vector<std::string> out;
    std::istringstream in(s);
    std::string w;
    while (in >> w) out.push_back(w);
    return out;
  }

  void problem(const std::string& what, int line = -1) {
    problems_.push_back({source_, line < 0 ? line_ : line, what});
  }

  bool number(const std::string& word, double& out) {
    if (word == "inf" || word == "+inf") return out = kInf, true;
    if (word == "-inf") return out = -kInf, true;
    if (word == "nan") return out = std::numeric_limits<double>::quiet_NaN(), true;
    char* end = nullptr;
    errno = 0;
    out = std::strtod(word.c_str(), &end);
    if (word.empty() || *end != '\0' || errno == ERANGE) {
      problem("'" + word + "' is not a number");
      return false;
    }
    return true;
  }

  bool boolean(const std::string& value, bool& out) {
    if (value == "true") return out = true, true;
    if (value == "false") return out = false, true;
    problem("expected true or false, found '" + value + "'");
    return false;
  }

  // fuzzylite parses these as functions or operators: a variable with such a name breaks
  // every rule that mentions it while the engine still reports itself ready.
  void check_name(const std::string& name) {
    static const std::set<std::string> reserved = {
        "and",  "or",  "not",  "is",    "if",       "then",   "with",      "gt",    "ge",   "eq",
        "neq",  "le",  "lt",   "min",   "max",      "acos",   "asin",      "atan",  "ceil", "cos",
        "cosh", "exp", "abs",  "fabs",  "floor",    "log",    "log10",     "round", "sin",  "sinh",
        "sqrt", "tan", "tanh", "log1p", "expm1",    "acosh",  "asinh",     "atanh", "pow",  "atan2",
        "fmod", "pi",  "e",    "very",  "somewhat", "seldom", "extremely", "any"};
    if (reserved.count(name))
      problem("name '" + name + "' is a keyword or function in fuzzylite; rename it");
    const bool valid = !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
      return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.';
    });
    if (!valid) problem("name '" + name + "' must contain only letters, digits, '_' and '.'");
  }

  void handle(const std::string& key, const std::string& value) {
    if (key == "Engine") {
      section_ = Section::kEngine;
      sys_.name_ = value;
      return;
    }
    if (key == "InputVariable") {
      section_ = Section::kInput;
      check_name(value);
      SugenoSystem::Input in{
          value, -kInf, kInf, false, static_cast<std::uint16_t>(sys_.terms_.size()), 0};
      sys_.inputs_.push_back(in);
      input_lines_.push_back(line_);
      return;
    }
    if (key == "OutputVariable") {
      section_ = Section::kOutput;
      check_name(value);
      SugenoSystem::Output out;
      out.name = value;
      out.min = -kInf;
      out.max = kInf;
      out.lock_range = false;
      out.default_value = std::numeric_limits<double>::quiet_NaN();
      sys_.outputs_.push_back(out);
      output_lines_.push_back(line_);
      return;
    }
    if (key == "RuleBlock") {
      if (section_ == Section::kRuleBlock || seen_rule_block_)
        problem("only one RuleBlock is supported");
      section_ = Section::kRuleBlock;
      seen_rule_block_ = true;
      return;
    }
    if (key == "description") return;
    switch (section_) {
      case Section::kNone:
        problem("'" + key + "' before any Engine or variable");
        return;
      case Section::kEngine:
        problem("unknown Engine key '" + key + "'");
        return;
      case Section::kInput:
        input_key(key, value);
        return;
      case Section::kOutput:
        output_key(key, value);
        return;
      case Section::kRuleBlock:
        rule_block_key(key, value);
        return;
    }
  }

  void range(const std::string& value, double& lo, double& hi) {
    const auto w = words(value);
    if (w.size() != 2) return problem("range needs two numbers");
    if (number(w[0], lo) && number(w[1], hi) && !(lo < hi))
      problem("range minimum must be below its maximum");
  }

  void enabled(const std::string& value) {
    bool on = true;
    if (boolean(value, on) && !on) problem("disabled variables are not supported");
  }

  void input_key(const std::string& key, const std::string& value) {
    auto& in = sys_.inputs_.back();
    if (key == "enabled") return enabled(value);
    if (key == "range") return range(value, in.min, in.max);
    if (key == "lock-range") {
      boolean(value, in.lock_range);
      return;
    }
    if (key == "term") return input_term(value);
    problem("unknown InputVariable key '" + key + "'");
  }

  void input_term(const std::string& value) {
    const auto w = words(value);
    if (w.size() < 2) return problem("term needs a name and a type");
    check_name(w[0]);
    Term term{TermKind::kTriangle, {0, 0, 0, 0}, 1.0};
    std::size_t need = 0;
    if (w[1] == "Triangle")
      term.kind = TermKind::kTriangle, need = 3;
    else if (w[1] == "Trapezoid")
      term.kind = TermKind::kTrapezoid, need = 4;
    else if (w[1] == "Ramp")
      term.kind = TermKind::kRamp, need = 2;
    else if (w[1] == "Gaussian")
      term.kind = TermKind::kGaussian, need = 2;
    else
      return problem("term '" + w[0] + "': unsupported type '" + w[1] +
                     "' (Triangle, Trapezoid, Ramp or Gaussian)");
    const std::size_t given = w.size() - 2;
    if (given != need && given != need + 1)
      return problem("term '" + w[0] + "': " + w[1] + " takes " + std::to_string(need) +
                     " parameters (and an optional height), found " + std::to_string(given));
    for (std::size_t i = 0; i < need; ++i)
      if (!number(w[2 + i], term.p[i])) return;
    if (given == need + 1 && !number(w[2 + need], term.height)) return;
    auto& in = sys_.inputs_.back();
    for (std::uint16_t t = in.first_term; t < in.first_term + in.term_count; ++t)
      if (sys_.term_names_[t] == w[0]) return problem("term '" + w[0] + "' defined twice");
    if (term.kind == TermKind::kGaussian && !(term.p[1] > 0.0))
      return problem("term '" + w[0] + "': Gaussian standard deviation must be > 0");
    for (std::size_t i = 0; i < need; ++i)
      if (std::isnan(term.p[i])) return problem("term '" + w[0] + "': a parameter is nan");
    if (!std::isfinite(term.height))
      return problem("term '" + w[0] + "': the height must be finite");
    // Triangle and Trapezoid vertices in order, a Ramp's two ends apart: fuzzylite would
    // accept the others and give memberships without meaning.
    if (term.kind == TermKind::kTriangle || term.kind == TermKind::kTrapezoid)
      for (std::size_t i = 1; i < need; ++i)
        if (term.p[i] < term.p[i - 1])
          return problem("term '" + w[0] + "': " + w[1] + " vertices must be in order (" +
                         w[2 + i - 1] + " > " + w[2 + i] + ")");
    if (term.kind == TermKind::kRamp && term.p[0] == term.p[1])
      return problem("term '" + w[0] + "': a Ramp's start and end must differ");
    sys_.terms_.push_back(term);
    sys_.term_names_.push_back(w[0]);
    term_lines_.push_back(line_);
    ++in.term_count;
  }

  void output_key(const std::string& key, const std::string& value) {
    auto& out = sys_.outputs_.back();
    if (key == "enabled") return enabled(value);
    if (key == "range") return range(value, out.min, out.max);
    if (key == "lock-range") {
      boolean(value, out.lock_range);
      return;
    }
    if (key == "aggregation") {
      if (value != "none" && !value.empty()) problem("a Sugeno output takes 'aggregation: none'");
      return;
    }
    if (key == "defuzzifier") {
      const auto w = words(value);
      if (w.empty() || w[0] != "WeightedAverage" ||
          (w.size() > 1 && w[1] != "TakagiSugeno" && w[1] != "Automatic"))
        problem("only the WeightedAverage defuzzifier (zero-order Sugeno) is supported");
      return;
    }
    if (key == "default") {
      number(value, out.default_value);
      return;
    }
    if (key == "lock-previous") {
      bool on = false;
      if (boolean(value, on) && on) problem("lock-previous: true is not supported");
      return;
    }
    if (key == "term") {
      const auto w = words(value);
      if (w.size() != 3 || w[1] != "Constant")
        return problem("output terms are 'NAME Constant VALUE' (zero-order Sugeno)");
      check_name(w[0]);
      if (std::find(out.term_names.begin(), out.term_names.end(), w[0]) != out.term_names.end())
        return problem("term '" + w[0] + "' defined twice");
      double v = 0.0;
      if (!number(w[2], v)) return;
      if (!std::isfinite(v)) return problem("term '" + w[0] + "': the constant must be finite");
      out.term_names.push_back(w[0]);
      out.term_values.push_back(v);
      return;
    }
    problem("unknown OutputVariable key '" + key + "'");
  }

  void rule_block_key(const std::string& key, const std::string& value) {
    if (key == "enabled") return enabled(value);
    if (key == "conjunction") {
      if (value == "Minimum")
        sys_.conjunction_ = Conjunction::kMinimum;
      else if (value == "AlgebraicProduct")
        sys_.conjunction_ = Conjunction::kProduct;
      else
        problem("conjunction must be Minimum or AlgebraicProduct, found '" + value + "'");
      return;
    }
    if (key == "disjunction" || key == "implication") {
      if (value != "none" && !value.empty())
        problem(key + " is not used by a zero-order Sugeno system: write '" + key + ": none'");
      return;
    }
    if (key == "activation") {
      if (value != "General" && !value.empty())
        problem("only 'activation: General' (every rule) is supported");
      return;
    }
    if (key == "rule") {
      rules_.push_back({line_, value});
      return;
    }
    problem("unknown RuleBlock key '" + key + "'");
  }

  int find_input(const std::string& name) const {
    for (std::size_t i = 0; i < sys_.inputs_.size(); ++i)
      if (sys_.inputs_[i].name == name) return static_cast<int>(i);
    return -1;
  }
  int find_output(const std::string& name) const {
    for (std::size_t i = 0; i < sys_.outputs_.size(); ++i)
      if (sys_.outputs_[i].name == name) return static_cast<int>(i);
    return -1;
  }

  // if X is [not] A and Y is B then Z is C [and W is D] [with w]
  void compile_rule(const PendingRule& pending) {
    line_ = pending.line;
    auto w = words(pending.text);
    SugenoSystem::Rule rule{static_cast<std::uint16_t>(sys_.antecedents_.size()), 0,
                            static_cast<std::uint16_t>(sys_.consequents_.size()), 0, 1.0};
    if (w.size() >= 2 && w[w.size() - 2] == "with") {
      if (!number(w.back(), rule.weight)) return;
      if (!(rule.weight >= 0.0 && rule.weight <= 1.0))
        return problem("rule weight must lie in [0, 1]");
      w.resize(w.size() - 2);
    }
    const auto then = std::find(w.begin(), w.end(), "then");
    if (w.empty() || w[0] != "if" || then == w.end())
      return problem("a rule reads 'if ... then ...'");
    std::vector<std::string> lhs(w.begin() + 1, then), rhs(then + 1, w.end());
    std::vector<SugenoSystem::Antecedent> ants;
    std::set<int> used_inputs;
    for (std::size_t i = 0; i < lhs.size();) {
      if (i > 0) {
        if (lhs[i] == "or") return problem("'or' is not supported (disjunction: none)");
        if (lhs[i] != "and") return problem("expected 'and', found '" + lhs[i] + "'");
        if (++i == lhs.size()) return problem("expected a proposition after 'and'");
      }
      const std::string& var = lhs[i];
      if (i + 1 >= lhs.size() || lhs[i + 1] != "is")
        return problem("expected '" + var + " is TERM'");
      bool negated = false;
      std::size_t t = i + 2;
      if (t < lhs.size() && lhs[t] == "not") negated = true, ++t;
      if (t >= lhs.size()) return problem("missing term after '" + var + " is'");
      const int input = find_input(var);
      if (input < 0) return problem("unknown input variable '" + var + "'");
      if (!used_inputs.insert(input).second)
        return problem("input '" + var + "' appears twice in one rule");
      const auto& in = sys_.inputs_[static_cast<std::size_t>(input)];
      int term = -1;
      for (std::uint16_t k = in.first_term; k < in.first_term + in.term_count; ++k)
        if (sys_.term_names_[k] == lhs[t]) term = k;
      if (term < 0) return problem("input '" + var + "' has no term '" + lhs[t] + "'");
      ants.push_back({static_cast<std::uint16_t>(term), negated});
      i = t + 1;
    }
    if (ants.empty()) return problem("a rule needs at least one proposition before 'then'");
    std::vector<SugenoSystem::Consequent> cons;
    for (std::size_t i = 0; i < rhs.size();) {
      if (i > 0) {
        if (rhs[i] != "and") return problem("expected 'and' between consequents");
        ++i;
      }
      if (i + 2 >= rhs.size() || rhs[i + 1] != "is")
        return problem("a consequent reads 'OUTPUT is TERM'");
      const int out = find_output(rhs[i]);
      if (out < 0) return problem("unknown output variable '" + rhs[i] + "'");
      const auto& o = sys_.outputs_[static_cast<std::size_t>(out)];
      const auto it = std::find(o.term_names.begin(), o.term_names.end(), rhs[i + 2]);
      if (it == o.term_names.end())
        return problem("output '" + rhs[i] + "' has no term '" + rhs[i + 2] + "'");
      cons.push_back({static_cast<std::uint16_t>(out),
                      o.term_values[static_cast<std::size_t>(it - o.term_names.begin())]});
      i += 3;
    }
    if (cons.empty()) return problem("a rule needs a consequent after 'then'");
    // Rules index their propositions with 16 bits.
    if (sys_.antecedents_.size() + ants.size() > UINT16_MAX ||
        sys_.consequents_.size() + cons.size() > UINT16_MAX)
      return problem("too many rules (at most 65535 propositions and as many consequents in all)");
    rule.antecedent_count = static_cast<std::uint16_t>(ants.size());
    rule.consequent_count = static_cast<std::uint16_t>(cons.size());
    sys_.antecedents_.insert(sys_.antecedents_.end(), ants.begin(), ants.end());
    sys_.consequents_.insert(sys_.consequents_.end(), cons.begin(), cons.end());
    sys_.rules_.push_back(rule);
    rule_keys_.push_back(ants);
    rule_key_lines_.push_back(pending.line);
  }

  // Every input's range, and a little beyond it, must be covered by some term (at the rule
  // threshold), or inputs there would fire nothing and the output fall back to its default.
  void check_coverage() {
    for (std::size_t i = 0; i < sys_.inputs_.size(); ++i) {
      const auto& in = sys_.inputs_[i];
      if (in.term_count == 0) {
        problem("input '" + in.name + "' has no terms", input_lines_[i]);
        continue;
      }
      if (!std::isfinite(in.min) || !std::isfinite(in.max)) {
        problem("input '" + in.name + "' needs a finite range", input_lines_[i]);
        continue;
      }
      const double span = in.max - in.min;
      std::vector<double> xs = {in.min - 1e6 * span, in.max + 1e6 * span};
      constexpr int kSamples = 4000;
      for (int k = -kSamples / 4; k <= kSamples + kSamples / 4; ++k)
        xs.push_back(in.min + span * k / kSamples);
      std::sort(xs.begin(), xs.end());
      double gap_start = std::numeric_limits<double>::quiet_NaN(), gap_end = 0.0;
      auto report = [&] {
        if (std::isnan(gap_start)) return;
        std::ostringstream msg;
        msg << "input '" << in.name << "': no term covers " << gap_start << " .. " << gap_end
            << (gap_start < in.min || gap_end > in.max
                    ? " (make the edge terms open-ended: a Ramp, or a Trapezoid with an "
                      "infinite vertex)"
                    : "");
        problem(msg.str(), input_lines_[i]);
        gap_start = std::numeric_limits<double>::quiet_NaN();
      };
      for (double x : xs) {
        double best = 0.0;
        for (std::uint16_t t = in.first_term; t < in.first_term + in.term_count; ++t)
          best = std::max(best, membership(sys_.terms_[t], x));
        if (best < kMachEps) {
          if (std::isnan(gap_start)) gap_start = x;
          gap_end = x;
        } else {
          report();
        }
      }
      report();
    }
  }

  // A grid rule base (every rule names every input with 'is') must have a rule for every
  // combination of input terms.
  void check_completeness() {
    const std::size_t n = sys_.inputs_.size();
    std::size_t combinations = 1;
    for (const auto& in : sys_.inputs_) combinations *= std::max<std::size_t>(1, in.term_count);
    if (combinations > 100000) return;
    std::set<std::vector<std::uint16_t>> present;
    for (const auto& ants : rule_keys_) {
      if (ants.size() != n) return;  // not a grid: rules with fewer inputs cover several cells
      std::vector<std::uint16_t> key(n);
      for (const auto& a : ants) {
        if (a.negated) return;
        for (std::size_t i = 0; i < n; ++i) {
          const auto& in = sys_.inputs_[i];
          if (a.term >= in.first_term && a.term < in.first_term + in.term_count) key[i] = a.term;
        }
      }
      present.insert(key);
    }
    std::vector<std::uint16_t> key(n);
    std::vector<std::size_t> idx(n, 0);
    int missing = 0;
    for (std::size_t c = 0; c < combinations; ++c) {
      std::string text;
      for (std::size_t i = 0; i < n; ++i) {
        key[i] = static_cast<std::uint16_t>(sys_.inputs_[i].first_term + idx[i]);
        text += (i ? " and " : "") + sys_.inputs_[i].name + " is " + sys_.term_names_[key[i]];
      }
      if (!present.count(key) && ++missing <= 20) problem("no rule for 'if " + text + "'", 0);
      for (std::size_t i = n; i-- > 0;) {
        if (++idx[i] < sys_.inputs_[i].term_count) break;
        idx[i] = 0;
      }
    }
    if (missing > 20) problem(std::to_string(missing - 20) + " more combinations have no rule", 0);
  }

  void finish() {
    if (sys_.inputs_.empty()) problem("no InputVariable", 0);
    if (sys_.outputs_.empty()) problem("no OutputVariable", 0);
    if (sys_.terms_.size() > SugenoSystem::kMaxTerms)
      problem("more than " + std::to_string(SugenoSystem::kMaxTerms) + " input terms", 0);
    if (sys_.outputs_.size() > SugenoSystem::kMaxOutputs)
      problem("more than " + std::to_string(SugenoSystem::kMaxOutputs) + " outputs", 0);
    for (std::size_t o = 0; o < sys_.outputs_.size(); ++o)
      if (sys_.outputs_[o].term_names.empty())
        problem("output '" + sys_.outputs_[o].name + "' has no terms", output_lines_[o]);
    for (const auto& r : rules_) compile_rule(r);
    if (rules_.empty()) problem("the RuleBlock has no rules", 0);
    for (std::size_t o = 0; o < sys_.outputs_.size(); ++o) {
      const bool used = std::any_of(sys_.consequents_.begin(), sys_.consequents_.end(),
                                    [&](const auto& c) { return c.output == o; });
      if (!used) problem("no rule sets output '" + sys_.outputs_[o].name + "'", output_lines_[o]);
    }
    check_coverage();
    if (problems_.empty()) check_completeness();
  }

  const std::string& text_;
  std::string source_;
  SugenoSystem sys_;
  Section section_ = Section::kNone;
  bool seen_rule_block_ = false;
  int line_ = 0;
  std::vector<int> input_lines_, output_lines_, term_lines_;
  std::vector<PendingRule> rules_;
  std::vector<std::vector<SugenoSystem::Antecedent>> rule_keys_;
  std::vector<int> rule_key_lines_;
  std::vector<LoadProblem> problems_;
};

SugenoSystem SugenoSystem::parse(const std::string& text, const std::string& source) {
  SugenoSystem sys = FllParser(text, source).run();
  for (const Term& t : sys.terms_) sys.hot_terms_.push_back({support_of(t), t});
  for (const Input& in : sys.inputs_)
    sys.hot_inputs_.push_back({in.min, in.max, in.first_term, in.term_count, in.lock_range});
  sys.build_grid();
  return sys;
}

SugenoSystem SugenoSystem::load(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw LoadError({{path, 0, "cannot open file"}});
  std::stringstream buffer;
  buffer << in.rdbuf();
  return parse(buffer.str(), path);
}

}  // namespace echelon::fuzzy
