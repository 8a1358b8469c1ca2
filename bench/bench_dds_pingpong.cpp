// The raw Fast DDS baseline of the control loop: one process publishes N RobotState samples
// (one per robot, the project's QoS profiles), N echo processes answer each with a
// WheelTorque straight from their listener, and the round trip (first state written -> all N
// answers held) is timed per tick. Same types, sizes and profiles as `echelon sim/robot`, none
// of echelon's code between them. Run inside a private network namespace
// (scripts/netns-run); prints median and p99.
//
//   bench_dds_pingpong PROFILES.xml DOMAIN ROBOTS TICKS
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <thread>
#include <vector>

#include "echelon.h"
#include "echelonPubSubTypes.h"
#include "echelon/common/dds.hpp"

namespace edds = echelon::dds;
namespace msg = echelon::msg;
using Clock = std::chrono::steady_clock;

namespace {

// Echo: answers its own robot's state with a torque from inside the listener.
class Echo : public edds::fdds::DataReaderListener {
 public:
  Echo(std::uint32_t id, edds::fdds::DataWriter* w) : id_(id), writer_(w) {}
  void on_data_available(edds::fdds::DataReader* reader) override {
    msg::RobotState s;
    edds::fdds::SampleInfo info;
    while (reader->take_next_sample(&s, &info) == edds::ReturnCode::RETCODE_OK) {
      if (!info.valid_data || s.robot_id() != id_) continue;
      msg::WheelTorque t;
      t.robot_id(id_);
      t.tick(s.tick());
      writer_->write(&t);
      last_ = s.tick();
    }
  }
  std::uint64_t last() const { return last_; }

 private:
  std::uint32_t id_;
  edds::fdds::DataWriter* writer_;
  std::uint64_t last_ = 0;
};

int echo(const char* profiles, std::uint32_t domain, std::uint32_t id, std::uint64_t ticks) {
  edds::Participant p(domain, profiles, "pingpong.echo");
  auto* st = p.topic<msg::RobotStatePubSubType>(edds::kStateTopic);
  auto* tt = p.topic<msg::WheelTorquePubSubType>(edds::kTorqueTopic);
  auto* w = p.writer(tt, "echelon.torque");
  Echo e(id, w);
  p.reader(st, "echelon.state.lockstep", &e);
  const auto end = Clock::now() + std::chrono::seconds(120);
  while (e.last() + 1 < ticks && Clock::now() < end)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  w->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(2, 0));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 5) {
    std::fprintf(stderr, "usage: %s PROFILES.xml DOMAIN ROBOTS TICKS\n", argv[0]);
    return 2;
  }
  const char* profiles = argv[1];
  const auto domain = static_cast<std::uint32_t>(std::atoi(argv[2]));
  const auto n = static_cast<std::uint32_t>(std::atoi(argv[3]));
  const auto ticks = static_cast<std::uint64_t>(std::atoll(argv[4]));
  std::vector<pid_t> children;
  for (std::uint32_t i = 0; i < n; ++i) {
    const pid_t pid = fork();
    if (pid == 0) _exit(echo(profiles, domain, i, ticks));
    children.push_back(pid);
  }
  std::vector<double> rtt_us;
  {
    edds::Inbox<msg::WheelTorque> answers;
    edds::Participant p(domain, profiles, "pingpong.sim");
    auto* st = p.topic<msg::RobotStatePubSubType>(edds::kStateTopic);
    auto* tt = p.topic<msg::WheelTorquePubSubType>(edds::kTorqueTopic);
    auto* w = p.writer(st, "echelon.state.lockstep");
    p.reader(tt, "echelon.torque", &answers);
    if (!edds::Participant::wait_for_readers(w, static_cast<int>(n), std::chrono::seconds(60))) {
      std::fprintf(stderr, "echo processes did not appear\n");
      return 1;
    }
    while (answers.matched() < static_cast<int>(n)) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    // Writer-side matching can precede reader-side matching: give discovery a moment, and
    // resend a tick whose answers do not come (counted as a lost tick, not timed).
    std::this_thread::sleep_for(std::chrono::seconds(1));
    std::uint64_t lost = 0;
    std::vector<edds::Inbox<msg::WheelTorque>::Item> items;
    for (std::uint64_t k = 0; k < ticks; ++k) {
      const auto t0 = Clock::now();
      for (std::uint32_t i = 0; i < n; ++i) {
        msg::RobotState s;
        s.robot_id(i);
        s.tick(k);
        w->write(&s);
      }
      std::uint32_t got = 0;
      bool resent = false;
      auto deadline = Clock::now() + std::chrono::seconds(1);
      while (got < n) {
        answers.drain(items, std::chrono::milliseconds(100));
        for (const auto& it : items) got += it.data.tick() == k;
        items.clear();
        if (got < n && Clock::now() > deadline) {
          for (std::uint32_t i = 0; i < n; ++i) {
            msg::RobotState s;
            s.robot_id(i);
            s.tick(k);
            w->write(&s);
          }
          resent = true;
          deadline = Clock::now() + std::chrono::seconds(1);
        }
      }
      if (resent) ++lost;
      else rtt_us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
    }
  }
  for (pid_t c : children) waitpid(c, nullptr, 0);
  if (rtt_us.empty()) return 1;
  std::sort(rtt_us.begin(), rtt_us.end());
  const auto at = [&](double q) { return rtt_us[static_cast<std::size_t>(q * (rtt_us.size() - 1))]; };
  std::printf("raw Fast DDS ping-pong, %u robots, %zu ticks: median %.1f us, p99 %.1f us\n", n,
              rtt_us.size(), at(0.5), at(0.99));
  return 0;
}
