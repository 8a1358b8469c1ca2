// The one place that sets up Fast DDS: participants come from the project's XML profiles
// (never the library's built-in default), as do their writers and readers (named profiles), and
// samples reach the services through inboxes (the listener stores; the service's loop computes).
#pragma once

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "echelon.h"
#include "echelon/common/guarded_type.hpp"

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace echelon::dds {

namespace fdds = eprosima::fastdds::dds;
using ReturnCode = eprosima::fastrtps::types::ReturnCode_t;

// The profiles file: --qos, else $ECHELON_QOS, else the project's deploy/qos/loopback.xml.
std::string profiles_file(const std::string& flag);

// DDS Security (docs/security.md): the folder of deploy/security/make-pki.sh, from
// $ECHELON_SECURITY (`echelon --security DIR` sets it, and the services a run starts inherit it);
// empty: no security. Every participant then authenticates with the identity its name says:
// sim, manager, recorder, robot_<id>, and operator for the operator's tools.
std::string security_dir();
std::string security_identity(const std::string& participant_name);

// The partition a robot writes its own pose, torque and link reports in, and the one every
// reader of them reads (permissions can tell robots apart by partition, not by key).
std::string robot_partition(std::uint32_t robot_id);
inline constexpr const char* kAllRobotsPartition = "robot_*";
// The partition a service (sim, manager, recorder) writes its words on echelon/service_ready
// in; the readers of that topic read every partition (kEveryPartition).
std::string service_partition(const std::string& service);
inline constexpr const char* kEveryPartition = "*";

// Set by SIGINT, SIGTERM, SIGHUP and SIGALRM (install_stop_handlers); every service loop polls
// it. g_stop_signal says which came.
extern std::atomic<bool> g_stop;
extern std::atomic<int> g_stop_signal;
void install_stop_handlers();
// What `echelon run` sends its services when the run overran its time (not an interrupt).
constexpr int kTimeoutSignal = SIGALRM;
// How the process is ending: "finished", "interrupted" or "timeout".
std::string stop_reason();

class WireImpairment;  // impaired_transport.hpp

class Participant {
 public:
  // Throws std::runtime_error when the profiles file does not load or lacks the profile:
  // the library default (multicast on every interface) is never a fallback.
  // `wire`: impair the RTPS datagrams this participant receives from other robots
  // (network.model: transport; UDP only then). `participant_id`: its RTPS participant id (and
  // so its ports) instead of the first free one: a service restarted in place of a killed one
  // must not take the dead one's ports, which the others still write to until its lease runs
  // out (seen: a restarted recorder that never received the plans).
  // `plain`: without DDS Security even when the fleet has it (the ROS 2 bridge's ROS side with
  // --ros-plain, on a domain of its own).
  Participant(std::uint32_t domain, const std::string& profiles_file, const std::string& name,
              std::shared_ptr<WireImpairment> wire = nullptr, int participant_id = -1,
              bool plain = false);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  template <class PubSubType>
  fdds::Topic* topic(const std::string& name) {
    fdds::TypeSupport type(new Guarded<PubSubType>());  // guarded_type.hpp: why
    type.register_type(participant_);
    return make_topic(name, type.get_type_name());
  }
  // `partition`: the publisher's (or subscriber's) partition; empty: the default one.
  fdds::DataWriter* writer(fdds::Topic* topic, const std::string& profile,
                           fdds::DataWriterListener* listener = nullptr,
                           const std::string& partition = "");
  fdds::DataReader* reader(fdds::Topic* topic, const std::string& profile,
                           fdds::DataReaderListener* listener = nullptr,
                           const std::string& partition = "");

  // Blocks until `writer` has matched at least `count` readers (false on timeout or stop).
  static bool wait_for_readers(fdds::DataWriter* writer, int count,
                               std::chrono::milliseconds timeout);

 private:
  fdds::Topic* make_topic(const std::string& name, const std::string& type);
  fdds::Publisher* publisher(const std::string& partition);
  fdds::Subscriber* subscriber(const std::string& partition);
  fdds::DomainParticipant* participant_ = nullptr;
  std::map<std::string, fdds::Publisher*> publishers_;  // by partition
  std::map<std::string, fdds::Subscriber*> subscribers_;
};

// Whose a sample is. Under DDS Security a participant's writers of what it says of itself are
// in its own partition (robot_<id>, service_<name>; its permissions grant no other), so a sample
// is its robot's (or service's) only when the id or name it carries is its writer's partition's:
// a robot holding a valid certificate could otherwise speak for another inside its own
// partition. Without security this is not checked (partitions are a convention there, not a
// guarantee). A sample that fails is dropped and its writer logged once.
// (`what` and `claim` only name the sample in the log: "a sample for robot", "2".)
bool sent_from(const fdds::InstanceHandle_t& writer, const std::string& owner_partition,
               const char* what, const std::string& claim);
inline bool sent_by_robot(const fdds::InstanceHandle_t& writer, std::uint32_t claimed_robot) {
  return sent_from(writer, robot_partition(claimed_robot), "a sample for robot",
                   std::to_string(claimed_robot));
}
// The samples that say whose they are.
inline bool admitted(const msg::RobotPose& s, const fdds::InstanceHandle_t& w) {
  return sent_by_robot(w, s.robot_id());
}
inline bool admitted(const msg::WheelTorque& s, const fdds::InstanceHandle_t& w) {
  return sent_by_robot(w, s.robot_id());
}
inline bool admitted(const msg::LinkStatus& s, const fdds::InstanceHandle_t& w) {
  return sent_by_robot(w, s.to_id());
}  // the receiving robot reports
inline bool admitted(const msg::NetStatus& s, const fdds::InstanceHandle_t& w) {
  return sent_by_robot(w, s.robot_id());
}
bool admitted(const msg::ServiceReady& s, const fdds::InstanceHandle_t& w);  // ready.cpp
template <class T>
bool admitted(const T&, const fdds::InstanceHandle_t&) {
  return true;
}
// How many samples sent_from has dropped in this process.
std::uint64_t forged_samples();

// Takes every sample in the listener thread into a queue and wakes the service's loop.
template <class T>
class Inbox : public fdds::DataReaderListener {
 public:
  struct Item {
    T data;
    fdds::InstanceHandle_t publication;
  };

  void on_data_available(fdds::DataReader* reader) override {
    T sample;
    fdds::SampleInfo info;
    std::vector<Item> got;
    while (reader->take_next_sample(&sample, &info) == ReturnCode::RETCODE_OK)
      if (info.valid_data && admitted(sample, info.publication_handle))
        got.push_back({sample, info.publication_handle});
    if (got.empty()) return;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      for (auto& g : got) queue_.push_back(std::move(g));
    }
    cv_.notify_all();
  }

  void on_subscription_matched(fdds::DataReader*,
                               const fdds::SubscriptionMatchedStatus& status) override {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      matched_ = status.current_count;
      if (status.current_count_change < 0) lost_.push_back(status.last_publication_handle);
    }
    cv_.notify_all();
  }

  // Moves everything queued into `out`; waits up to `timeout` for the first item.
  bool drain(std::vector<Item>& out, std::chrono::microseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    if (queue_.empty())
      cv_.wait_for(lock, timeout, [&] { return !queue_.empty() || g_stop.load(); });
    if (queue_.empty()) return false;
    while (!queue_.empty()) {
      out.push_back(std::move(queue_.front()));
      queue_.pop_front();
    }
    return true;
  }

  // Publications that went away since the last call (their writers unmatched).
  std::vector<fdds::InstanceHandle_t> lost() {
    std::lock_guard<std::mutex> lock(mutex_);
    return std::exchange(lost_, {});
  }
  int matched() {
    std::lock_guard<std::mutex> lock(mutex_);
    return matched_;
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<Item> queue_;
  std::vector<fdds::InstanceHandle_t> lost_;
  int matched_ = 0;
};

// Every topic of the project (endpoints.hpp), created on a participant (types registered as
// needed).
struct Topics {
  fdds::Topic* world;  // WorldState
  fdds::Topic* torque;
  fdds::Topic* plan;
  fdds::Topic* request;
  fdds::Topic* status;
  fdds::Topic* ready;        // ServiceReady
  fdds::Topic* pose;         // RobotPose, robot to robot
  fdds::Topic* links;        // LinkStatus
  fdds::Topic* net_request;  // NetRequest (echelon net set)
  fdds::Topic* net_status;   // NetStatus
};
Topics make_topics(Participant& p);

// The largest domain id whose ports fit for every participant id the project uses (up to 99,
// late_participant_id): the user unicast port 7400 + 250 d + 11 + 2 id must stay below 65536,
// which at 232 holds only up to id 62.
constexpr std::uint32_t kMaxDomain = 231;

// The participant id of a participant that joins a running domain (operator tools, restarted
// services): 50 + pid % 40, above the run's own (which take the first free ids from 0), so it
// never takes the ports of one that was killed and is still written to until its lease runs
// out (seen: a restarted recorder that never got its plans; a status probe, 2 s after a
// SIGKILL, that found no robot). Within the 100 ports the initial peers are probed on.
// `nth`: the nth of several in one process (echelon robots --resume), each an id of its own: a
// participant id taken in the process fails the creation, and in Fast DDS 2.9.1 a later
// participant's reader of that process then crashed (a pure virtual call in
// DataReaderImpl::enable).
int late_participant_id(int nth = 0);

// The names of the participants heard on `domain` within `listen` (from a short-lived probe of
// the project's profile): another run on the domain shows up here. The probe stops early once
// it has heard a participant whose name is `enough`. Under security, only participants that
// authenticated with the fleet's CAs: anyone can announce a name.
std::set<std::string> participants_on(std::uint32_t domain, const std::string& profiles_file,
                                      std::chrono::milliseconds listen,
                                      const std::function<bool(const std::string&)>& enough = {});

// A domain id for a run that nothing else on this machine uses at the same time: from the
// process id, within Fast DDS's range.
std::uint32_t pick_domain();

}  // namespace echelon::dds
