// echelon sweep: a scenario over a grid of one-way delays and loss rates on every
// robot-to-robot link, over seeds, with and without the followers' delay compensation. The sim
// model runs each cell in process on the sim-time link model (in parallel on the cores); the
// transport model runs it over DDS in real time (`echelon run` of the cell as a child process,
// the impairment on the RTPS datagrams), one cell at a time by default. Writes sweep.csv (one
// row per cell, seed and compensation) and the heatmaps (tools/plot_sweep.py).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace echelon::sweep {

struct Options {
  std::string scenario;
  std::string out;
  std::vector<double> delays_ms = {0, 10, 20, 50, 100, 200};
  std::vector<double> losses = {0, 0.05, 0.1, 0.2, 0.3, 0.5};
  std::vector<std::uint64_t> seeds;  // empty: 1-20
  std::string model = "sim";
  std::string compensation = "both";  // on, off or both
  int jobs = 0;                       // 0: one per core (sim), one (transport)
  std::uint32_t domain = 0;           // transport: the first cell domain (0: pick one)
  std::string qos;                    // transport: QoS profiles file for the cells' runs
  bool plots = true;
};

// Parses "1-20" or "1,4,9" (throws InputError).
std::vector<std::uint64_t> parse_seeds(const std::string& text);
// Parses "0,10,20" (throws InputError naming `what`).
std::vector<double> parse_list(const std::string& text, const std::string& what);

int run(const Options& o);

}  // namespace echelon::sweep
