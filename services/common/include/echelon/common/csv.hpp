// Small CSV helpers: a reader that names file, line and column in its errors, and writers for
// the trajectory formats.
#pragma once

#include <string>
#include <vector>

#include "echelon/simulator/open_loop.hpp"

namespace echelon::csv {

struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  std::vector<int> line_numbers;  // source line of each row
};

// Reads a numeric CSV whose header must be exactly `expected_header`. Throws InputError
// naming the file, line and column of the first problem.
Table read_numeric(const std::string& path, const std::vector<std::string>& expected_header);

// The torque file of `echelon simulate --torque-file` (header t,tau_l,tau_r).
sim::TorqueSchedule read_torque_schedule(const std::string& path);

// Columns t,x0,y0,phi,xc,yc,wl,wr.
void write_trajectory(const std::string& path, const std::vector<sim::TrajectorySample>& s);

}  // namespace echelon::csv
