// echelon fis eval FILE.fll: evaluate a rule base on CSV rows from stdin, write CSV to stdout,
// so the engine can be compared with fuzzylite's own tool on the same file.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>

#include "commands.hpp"
#include "echelon/common/error.hpp"
#include "echelon/controllers/fuzzy.hpp"

namespace echelon::cli {

namespace {

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream in(line);
  std::string cell;
  while (std::getline(in, cell, ',')) {
    const auto a = cell.find_first_not_of(" \t\r");
    const auto b = cell.find_last_not_of(" \t\r");
    cells.push_back(a == std::string::npos ? "" : cell.substr(a, b - a + 1));
  }
  return cells;
}

void run_eval(const std::string& file) {
  const fuzzy::SugenoSystem fis = fuzzy::SugenoSystem::load(file);
  std::string line;
  if (!std::getline(std::cin, line)) throw InputError("stdin: no header line");
  const auto header = split_csv(line);
  // Columns may come in any order; each input must appear once.
  std::vector<std::size_t> column_of(fis.input_count());
  for (std::size_t i = 0; i < fis.input_count(); ++i) {
    const auto it = std::find(header.begin(), header.end(), fis.input_name(i));
    if (it == header.end())
      throw InputError("stdin:1: header lacks input '" + fis.input_name(i) + "'");
    column_of[i] = static_cast<std::size_t>(it - header.begin());
  }
  for (std::size_t o = 0; o < fis.output_count(); ++o)
    std::printf("%s%s", o ? "," : "", fis.output_name(o).c_str());
  std::printf("\n");
  std::vector<double> in(fis.input_count()), out(fis.output_count());
  int number = 1;
  while (std::getline(std::cin, line)) {
    ++number;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const auto cells = split_csv(line);
    if (cells.size() != header.size())
      throw InputError("stdin:" + std::to_string(number) + ": expected " +
                       std::to_string(header.size()) + " values");
    for (std::size_t i = 0; i < in.size(); ++i) {
      const std::string& c = cells[column_of[i]];
      char* end = nullptr;
      in[i] = std::strtod(c.c_str(), &end);
      if (c.empty() || *end != '\0')
        throw InputError("stdin:" + std::to_string(number) + ": '" + c + "' is not a number");
    }
    fis.evaluate(in, out);
    for (std::size_t o = 0; o < out.size(); ++o) std::printf("%s%.17g", o ? "," : "", out[o]);
    std::printf("\n");
  }
}

}  // namespace

void add_fis(CLI::App& app) {
  CLI::App* fis = app.add_subcommand("fis", "Fuzzy rule bases (fuzzylite FLL files)");
  fis->require_subcommand(1);
  auto file = std::make_shared<std::string>();
  CLI::App* eval = fis->add_subcommand(
      "eval", "Evaluate FILE.fll on CSV from stdin (header: input names); CSV to stdout");
  eval->add_option("file", *file, "FLL rule base")->required()->check(CLI::ExistingFile);
  eval->callback([file] {
    try {
      run_eval(*file);
    } catch (const fuzzy::LoadError& e) {
      throw InputError(e.what());
    }
  });
  auto check_file = std::make_shared<std::string>();
  CLI::App* check = fis->add_subcommand("check", "Load FILE.fll and list every problem");
  check->add_option("file", *check_file, "FLL rule base")->required()->check(CLI::ExistingFile);
  check->callback([check_file] {
    try {
      const auto fis = fuzzy::SugenoSystem::load(*check_file);
      std::printf("%s: ok (%zu inputs, %zu outputs, %zu rules)\n", check_file->c_str(),
                  fis.input_count(), fis.output_count(), fis.rule_count());
    } catch (const fuzzy::LoadError& e) {
      throw InputError(e.what());
    }
  });
}

}  // namespace echelon::cli
