// The simulator's checkpoint: the whole tick object (experiment::Fleet::Checkpoint) at the start
// of a tick, written before that tick's world sample goes out, so that a simulator started
// again with --resume publishes exactly the tick the agents wait for and the run goes on as if
// nothing had happened (a lockstep run stays byte-identical: tests/integration/sim_restart.sh).
//
// Two slots, checkpoint.0 and checkpoint.1 in the run folder, written alternately in place (one
// pwrite per tick, no rename, no fsync: it must survive the process, not the machine). Each is
// text, its numbers in hexadecimal floating point (exact), ending in a checksum line: a slot
// cut short by a kill mid-write fails its checksum and the other slot, one tick older, is used.
#pragma once

#include <optional>
#include <string>

#include "echelon/experiment/fleet.hpp"

namespace echelon::checkpoint {

std::string encode(const experiment::Fleet::Checkpoint& c);
void encode(const experiment::Fleet::Checkpoint& c, std::string& out);  // replaces out's text
// nullopt when the text is not a whole checkpoint (cut short, or its checksum fails).
std::optional<experiment::Fleet::Checkpoint> decode(const std::string& text);

class Writer {
 public:
  explicit Writer(const std::string& dir);  // throws std::runtime_error if it cannot write there
  ~Writer();
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;
  void write(const experiment::Fleet::Checkpoint& c);  // into slot tick % 2

 private:
  int fd_[2] = {-1, -1};
  std::string buffer_;
};

// The newest whole checkpoint in `dir` (nullopt: none).
std::optional<experiment::Fleet::Checkpoint> read_newest(const std::string& dir);

}  // namespace echelon::checkpoint
