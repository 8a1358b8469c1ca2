// The operator's side of the request topics, shared by the CLI (echelon formation, echelon net
// set) and the monitor's page: a request is resent until answered, because the manager's or a
// robot's reader may match this writer a moment after this writer matched it and drop what came
// in between (the manager answers a repeated request without applying it twice; a robot given
// the same impairment again changes nothing).
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <string>

#include "echelon.h"
#include "echelon/common/dds.hpp"

namespace echelon::operator_client {

// A client name for the requests of this process: PREFIX-PID-RANDOM. The manager recognises a
// repeated request by (client, id), and the process id alone repeats across containers (every
// container's first process is pid 1): two operators of two containers would be taken for one.
std::string unique_name(const std::string& prefix);

// An impairment as `echelon net set` takes it: the reason it is refused, or nothing.
std::optional<std::string> check_impairment(double delay_ms, double jitter_ms, double loss,
                                            double duplicate);

struct FormationAnswer {
  enum class Outcome { kAnswered, kNoManager, kNoAnswer } outcome = Outcome::kNoAnswer;
  msg::FormationStatus status;  // when answered
};

struct Impairment {
  long from = -1, to = -1;  // -1: every robot
  double delay_ms = 0, jitter_ms = 0, loss = 0, duplicate = 0;
};

// A participant that speaks for an operator: its request writers and answer readers. Safe to
// call from several threads (one request at a time). Readers of other topics may be added on
// participant() if their inboxes outlive this client (its participant's listeners run until
// it is deleted).
class Client {
 public:
  // `client`: the name its requests carry (answers come back addressed to it).
  Client(std::uint32_t domain, const std::string& profiles_file,
         const std::string& participant_name, std::string client, int participant_id);

  dds::Participant& participant() { return participant_; }
  const dds::Topics& topics() const { return topics_; }

  // "set" (shape, at_s < 0: as soon as possible) or "list".
  FormationAnswer formation(const std::string& command, const std::string& shape, double at_s,
                            std::chrono::milliseconds timeout);
  // Every receiving robot's answer, by robot id: collected for a second after the first one
  // (at once when the request names one robot), within `timeout`. Empty: none answered
  // (`robots_seen` says whether any robot's reader was there at all).
  std::map<std::uint32_t, msg::NetStatus> impair(const Impairment& m,
                                                 std::chrono::milliseconds timeout,
                                                 bool* robots_seen = nullptr);

 private:
  std::mutex mutex_;
  std::string client_;
  std::uint32_t next_id_ = 1;
  // Declared before the participant: they outlive its listeners.
  dds::Inbox<msg::FormationStatus> formation_answers_;
  dds::Inbox<msg::NetStatus> net_answers_;
  dds::Participant participant_;
  dds::Topics topics_;
  dds::fdds::DataWriter* formation_writer_;
  dds::fdds::DataWriter* net_writer_;
};

}  // namespace echelon::operator_client
