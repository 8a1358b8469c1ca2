// The formation manager's answers to runtime requests, without the middleware: a request that
// names an unknown command or shape, a time that is not a number, already past or after the
// run's end, or a shape the robots cannot fill, is refused with the reason; a request sent
// again (operators resend until answered) gets the same answer and is applied once.
// tests/fuzz/fuzz_request.cpp feeds it arbitrary requests.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>

#include "echelon/common/scenario.hpp"
#include "echelon/formation/plan.hpp"

namespace echelon::manager {

struct Request {
  std::string client;
  std::uint32_t id = 0;
  std::string command;  // "set" or "list"
  std::string shape;
  double at_time_s = -1.0;  // negative: as soon as possible
};

struct Answer {
  bool accepted = false;
  std::string reason;  // why refused, or what was done; for "list", the shapes
  std::uint32_t epoch = 0;
  std::optional<formation::Plan> plan;  // a new plan to publish (set, accepted, first time)
  bool repeated = false;                // the same answer as before: nothing to apply
};

class RequestDesk {
 public:
  // `epoch`: the newest plan epoch in force (the manager's plans go on from it).
  RequestDesk(const Scenario& sc, std::uint32_t epoch) : sc_(sc), epoch_(epoch) {}

  // The answer to `r` at sim time `now_s`.
  Answer handle(const Request& r, double now_s);
  std::uint32_t epoch() const { return epoch_; }

 private:
  Answer decide(const Request& r, double now_s);

  const Scenario& sc_;
  std::uint32_t epoch_;
  std::map<std::pair<std::string, std::uint32_t>, Answer> answered_;
};

}  // namespace echelon::manager
