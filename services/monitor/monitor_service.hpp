// echelon monitor: a web page of a running fleet (or of a finished run's results folder).
#pragma once

#include <cstdint>
#include <string>

namespace echelon::monitor {

struct Options {
  std::uint32_t domain = 0;
  std::string qos;
  std::string listen = "127.0.0.1:8080";  // HOST:PORT; port 0: any free port (printed)
  std::string scenario;    // optional: the run's scenario (the leader's path and the outlines)
  std::string replay;      // a results folder: replay it instead of joining a domain
  double timeout_s = 5.0;  // how long a request from the page waits for its answer
};

int run(const Options& o);

}  // namespace echelon::monitor
