// The raw Fast DDS baseline of the control loop: one process publishes a WorldState sample of
// N robots per tick (the project's QoS profiles), N echo processes answer it with a
// WheelTorque straight from their listener, and the round trip (world written -> all N
// answers held) is timed per tick. Same types, sizes and profiles as `echelon sim/robot`, none
// of echelon's code between them. Run inside a private network namespace
// (scripts/netns-run); prints median and p99. --bystanders adds the readers of echelon's
// recorder and manager; --poses the robot-to-robot pose exchange: each echo also writes its
// RobotPose each tick and reads every robot's (N (N - 1) samples a tick, reliable as in
// lockstep), without waiting for them (echelon's robots wait for their peers' poses of the
// tick before: the load, not the dependency).
//
//   bench_dds_pingpong PROFILES.xml DOMAIN ROBOTS TICKS [--bystanders] [--poses]
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "echelon.h"
#include "echelon/common/dds.hpp"
#include "echelon/common/endpoints.hpp"
#include "echelonPubSubTypes.h"

namespace edds = echelon::dds;
namespace msg = echelon::msg;
using Clock = std::chrono::steady_clock;

namespace {

// Echo of a world-state sample (every robot in one sample): answers with its robot's torque.
class WorldEcho : public edds::fdds::DataReaderListener {
 public:
  WorldEcho(std::uint32_t id, edds::fdds::DataWriter* w, edds::fdds::DataWriter* poses)
      : id_(id), writer_(w), poses_(poses) {}
  void on_data_available(edds::fdds::DataReader* reader) override {
    edds::fdds::SampleInfo info;
    while (reader->take_next_sample(&world_, &info) == edds::ReturnCode::RETCODE_OK) {
      if (!info.valid_data) continue;
      msg::WheelTorque t;
      t.robot_id(id_);
      t.tick(world_.tick());
      writer_->write(&t);
      if (poses_) {
        pose_.robot_id(id_);
        pose_.tick(world_.tick());
        pose_.seq(world_.tick());
        poses_->write(&pose_);
      }
      last_ = world_.tick();
    }
  }
  std::uint64_t last() const { return last_; }

 private:
  std::uint32_t id_;
  edds::fdds::DataWriter* writer_;
  edds::fdds::DataWriter* poses_;  // --poses, else null
  msg::WorldState world_;
  msg::RobotPose pose_;
  std::uint64_t last_ = 0;
};

// Takes every sample and does nothing with it (bystanders, the echoes' pose readers).
template <class T>
class Drain : public edds::fdds::DataReaderListener {
 public:
  void on_data_available(edds::fdds::DataReader* reader) override {
    edds::fdds::SampleInfo info;
    while (reader->take_next_sample(&sample_, &info) == edds::ReturnCode::RETCODE_OK) ++count_;
  }
  std::uint64_t count_ = 0;

 private:
  T sample_;
};

int echo(const char* profiles, std::uint32_t domain, std::uint32_t id, std::uint64_t ticks,
         bool poses) {
  Drain<msg::RobotPose> peers;
  edds::Participant p(domain, profiles, "pingpong.echo");
  auto* st = p.topic<msg::WorldStatePubSubType>(edds::kWorld.topic);
  auto* tt = p.topic<msg::WheelTorquePubSubType>(edds::kTorque.topic);
  auto* w = p.writer(tt, edds::profile(edds::kTorque, edds::Mode::kLockstep));
  edds::fdds::DataWriter* pw = nullptr;
  if (poses) {
    auto* pt = p.topic<msg::RobotPosePubSubType>(edds::kPose.topic);
    pw = p.writer(pt, edds::profile(edds::kPose, edds::Mode::kLockstep));
    p.reader(pt, edds::profile(edds::kPose, edds::Mode::kLockstep), &peers);
  }
  WorldEcho e(id, w, pw);
  p.reader(st, edds::profile(edds::kWorld, edds::Mode::kLockstep), &e);
  const auto end = Clock::now() + std::chrono::seconds(120);
  while (e.last() + 1 < ticks && Clock::now() < end)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  w->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(2, 0));
  return 0;
}

// A bystander with the readers of echelon's recorder (world reliable, torques) or manager
// (world best effort): it takes every sample and does nothing with it.
int observe(const char* profiles, std::uint32_t domain, bool recorder, std::uint64_t ticks) {
  Drain<msg::WorldState> worlds;
  Drain<msg::WheelTorque> torques;
  edds::Participant p(domain, profiles, "pingpong.observer");
  p.reader(p.topic<msg::WorldStatePubSubType>(edds::kWorld.topic),
           edds::profile(edds::kWorld, recorder ? edds::Mode::kLockstep : edds::Mode::kRealtime),
           &worlds);
  if (recorder)
    p.reader(p.topic<msg::WheelTorquePubSubType>(edds::kTorque.topic),
             edds::profile(edds::kTorque, edds::Mode::kLockstep), &torques);
  const auto end = Clock::now() + std::chrono::seconds(120);
  while (worlds.count_ + 1 < ticks && Clock::now() < end)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  bool bystanders = false, poses = false, usage = argc < 5;
  for (int i = 5; i < argc; ++i) {
    const std::string flag = argv[i];
    bystanders = bystanders || flag == "--bystanders";
    poses = poses || flag == "--poses";
    usage = usage || (flag != "--bystanders" && flag != "--poses");
  }
  if (usage) {
    std::fprintf(stderr, "usage: %s PROFILES.xml DOMAIN ROBOTS TICKS [--bystanders] [--poses]\n",
                 argv[0]);
    return 2;
  }
  const char* profiles = argv[1];
  const auto domain = static_cast<std::uint32_t>(std::atoi(argv[2]));
  const auto n = static_cast<std::uint32_t>(std::atoi(argv[3]));
  const auto ticks = static_cast<std::uint64_t>(std::atoll(argv[4]));
  std::vector<pid_t> children;
  for (std::uint32_t i = 0; i < n; ++i) {
    const pid_t pid = fork();
    if (pid == 0) _exit(echo(profiles, domain, i, ticks, poses));
    children.push_back(pid);
  }
  for (int b = 0; bystanders && b < 2; ++b) {
    const pid_t pid = fork();
    if (pid == 0) _exit(observe(profiles, domain, b == 0, ticks));
    children.push_back(pid);
  }
  std::vector<double> rtt_us;
  {
    edds::Inbox<msg::WheelTorque> answers;
    edds::Participant p(domain, profiles, "pingpong.sim");
    auto* tt = p.topic<msg::WheelTorquePubSubType>(edds::kTorque.topic);
    auto* w = p.writer(p.topic<msg::WorldStatePubSubType>(edds::kWorld.topic),
                       edds::profile(edds::kWorld, edds::Mode::kLockstep));
    p.reader(tt, edds::profile(edds::kTorque, edds::Mode::kLockstep), &answers);
    msg::WorldState world;
    world.robots().resize(n);
    for (std::uint32_t i = 0; i < n; ++i) world.robots()[i].robot_id(i);
    auto publish = [&](std::uint64_t k) {
      world.tick(k);
      for (auto& r : world.robots()) r.tick(k);
      w->write(&world);
    };
    if (!edds::Participant::wait_for_readers(w, static_cast<int>(n) + (bystanders ? 2 : 0),
                                             std::chrono::seconds(60))) {
      std::fprintf(stderr, "echo processes did not appear\n");
      return 1;
    }
    while (answers.matched() < static_cast<int>(n))
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    // Writer-side matching can precede reader-side matching: give discovery a moment, and
    // resend a tick whose answers do not come (counted as a lost tick, not timed).
    std::this_thread::sleep_for(std::chrono::seconds(1));
    std::uint64_t lost = 0;
    std::vector<edds::Inbox<msg::WheelTorque>::Item> items;
    for (std::uint64_t k = 0; k < ticks; ++k) {
      const auto t0 = Clock::now();
      publish(k);
      std::uint32_t got = 0;
      bool resent = false;
      auto deadline = Clock::now() + std::chrono::seconds(1);
      while (got < n) {
        answers.drain(items, std::chrono::milliseconds(100));
        for (const auto& it : items) got += it.data.tick() == k;
        items.clear();
        if (got < n && Clock::now() > deadline) {
          publish(k);
          resent = true;
          deadline = Clock::now() + std::chrono::seconds(1);
        }
      }
      if (resent)
        ++lost;
      else
        rtt_us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
    }
  }
  for (pid_t c : children) waitpid(c, nullptr, 0);
  if (rtt_us.empty()) return 1;
  std::sort(rtt_us.begin(), rtt_us.end());
  const auto at = [&](double q) {
    return rtt_us[static_cast<std::size_t>(q * (rtt_us.size() - 1))];
  };
  std::printf("raw Fast DDS ping-pong%s%s, %u robots, %zu ticks: median %.1f us, p99 %.1f us\n",
              bystanders ? " with recorder and manager bystanders" : "",
              poses ? " and the pose exchange" : "", n, rtt_us.size(), at(0.5), at(0.99));
  return 0;
}
