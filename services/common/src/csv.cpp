#include "echelon/common/csv.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "echelon/common/error.hpp"

namespace echelon::csv {

namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) {
    const auto first = cell.find_first_not_of(" \t\r");
    const auto last = cell.find_last_not_of(" \t\r");
    cells.push_back(first == std::string::npos ? "" : cell.substr(first, last - first + 1));
  }
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

std::string join(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : ",") + s;
  return out;
}

}  // namespace

Table read_numeric(const std::string& path, const std::vector<std::string>& expected_header) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open file");
  Table table;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    auto cells = split(line);
    if (table.header.empty()) {
      if (cells != expected_header)
        throw InputError(path + ":" + std::to_string(number) + ": header must be '" +
                         join(expected_header) + "', found '" + join(cells) + "'");
      table.header = cells;
      continue;
    }
    if (cells.size() != expected_header.size())
      throw InputError(path + ":" + std::to_string(number) + ": expected " +
                       std::to_string(expected_header.size()) + " values, found " +
                       std::to_string(cells.size()));
    std::vector<double> values;
    for (std::size_t c = 0; c < cells.size(); ++c) {
      char* end = nullptr;
      errno = 0;
      const double v = std::strtod(cells[c].c_str(), &end);
      if (cells[c].empty() || *end != '\0' || errno == ERANGE)
        throw InputError(path + ":" + std::to_string(number) + ": column '" + expected_header[c] +
                         "': '" + cells[c] + "' is not a number");
      values.push_back(v);
    }
    table.rows.push_back(std::move(values));
    table.line_numbers.push_back(number);
  }
  if (table.header.empty()) throw InputError(path + ": file is empty (no header)");
  return table;
}

sim::TorqueSchedule read_torque_schedule(const std::string& path) {
  const Table t = read_numeric(path, {"t", "tau_l", "tau_r"});
  if (t.rows.empty()) throw InputError(path + ": no data rows after the header");
  sim::TorqueSchedule schedule;
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    const auto& r = t.rows[i];
    const std::string where = path + ":" + std::to_string(t.line_numbers[i]) + ": ";
    for (std::size_t c = 0; c < r.size(); ++c)
      if (!std::isfinite(r[c]))
        throw InputError(where + "column '" + t.header[c] + "' is not finite");
    if (!schedule.rows.empty() && r[0] <= schedule.rows.back().t_s)
      throw InputError(where + "time " + std::to_string(r[0]) + " does not increase");
    schedule.rows.push_back({r[0], {r[1], r[2]}});
  }
  return schedule;
}

void write_trajectory(const std::string& path, const std::vector<sim::TrajectorySample>& s) {
  std::ofstream out(path);
  if (!out) throw InputError(path + ": cannot write file");
  out.precision(12);
  out << "t,x0,y0,phi,xc,yc,wl,wr\n";
  for (const auto& r : s)
    out << r.t_s << ',' << r.x0_m << ',' << r.y0_m << ',' << r.phi_rad << ',' << r.xc_m << ','
        << r.yc_m << ',' << r.wl_radps << ',' << r.wr_radps << '\n';
  if (!out) throw InputError(path + ": write failed");
}

}  // namespace echelon::csv
