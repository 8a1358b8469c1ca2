// echelon run: the main job. Resolves the scenario, then runs it either in this process or as
// separate processes over DDS (simulator, manager, recorder, one agent per robot), and writes
// the results folder.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace echelon::run {

struct Options {
  std::string scenario;
  std::string out;
  bool in_process = false;
  std::uint32_t domain = 0;  // 0: pick one
  std::string qos;
  std::string log_level = "info";
  double timeout_s = 0.0;  // 0: duration-based
  std::optional<std::uint64_t> seed;  // replaces the scenario's
};

int run(const Options& o);

}  // namespace echelon::run
