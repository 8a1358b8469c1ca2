#include "echelon/common/dds.hpp"

#include "echelon/common/impaired_transport.hpp"

#include <algorithm>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>

#include <csignal>
#include <mutex>
#include <set>
#include <cstdlib>
#include <stdexcept>
#include <thread>
#include <unistd.h>

namespace echelon::dds {

std::atomic<bool> g_stop{false};
std::atomic<int> g_stop_signal{0};

namespace {
void on_signal(int signal) {
  g_stop_signal.store(signal);
  g_stop.store(true);
}
}  // namespace

void install_stop_handlers() {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::signal(SIGHUP, on_signal);   // the terminal went away: stop like Ctrl-C
  std::signal(SIGALRM, on_signal);  // the launcher's timeout (kTimeoutSignal)
}

std::string stop_reason() {
  const int s = g_stop_signal.load();
  return !g_stop ? "finished" : s == kTimeoutSignal ? "timeout" : "interrupted";
}

std::string profiles_file(const std::string& flag) {
  if (!flag.empty()) return flag;
  if (const char* env = std::getenv("ECHELON_QOS"); env && *env) return env;
  return ECHELON_DEFAULT_QOS;
}

int late_participant_id() { return 50 + static_cast<int>(::getpid() % 40); }

std::uint32_t pick_domain() { return 1 + static_cast<std::uint32_t>(::getpid()) % 200; }

namespace {

// The project's participant profile: never the library's default.
fdds::DomainParticipantQos participant_qos(const std::string& file, const std::string& name) {
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  if (factory->load_XML_profiles_file(file) != ReturnCode::RETCODE_OK)
    throw std::runtime_error("dds: cannot load the QoS profiles file " + file);
  fdds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile("echelon.participant", qos) !=
      ReturnCode::RETCODE_OK)
    throw std::runtime_error("dds: " + file + " has no participant profile 'echelon.participant'");
  qos.name(name);
  return qos;
}

class DiscoveryLog : public fdds::DomainParticipantListener {
 public:
  void on_participant_discovery(fdds::DomainParticipant*,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    if (info.status != eprosima::fastrtps::rtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT) return;
    std::lock_guard<std::mutex> lock(mutex_);
    names_.insert(info.info.m_participantName.to_string());
  }
  std::set<std::string> names() {
    std::lock_guard<std::mutex> lock(mutex_);
    return names_;
  }

 private:
  std::mutex mutex_;
  std::set<std::string> names_;
};

}  // namespace

std::set<std::string> participants_on(std::uint32_t domain, const std::string& file,
                                      std::chrono::milliseconds listen,
                                      const std::function<bool(const std::string&)>& enough) {
  DiscoveryLog log;  // outlives the participant
  fdds::DomainParticipantQos qos = participant_qos(file, "echelon.probe");
  qos.wire_protocol().participant_id = late_participant_id();
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipant* p = factory->create_participant(domain, qos, &log);
  if (!p) {
    qos.wire_protocol().participant_id = -1;
    p = factory->create_participant(domain, qos, &log);
  }
  if (!p) throw std::runtime_error("dds: cannot create a participant on domain " + std::to_string(domain));
  // Until the window ends, or a participant that is `enough` is heard.
  const auto end = std::chrono::steady_clock::now() + listen;
  while (std::chrono::steady_clock::now() < end) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    const auto heard = log.names();
    if (enough && std::any_of(heard.begin(), heard.end(), enough)) break;
  }
  p->set_listener(nullptr);
  factory->delete_participant(p);
  return log.names();
}

Participant::Participant(std::uint32_t domain, const std::string& file, const std::string& name,
                         std::shared_ptr<WireImpairment> wire, int participant_id) {
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos qos = participant_qos(file, name);
  if (wire) impair_transports(qos, std::move(wire));
  if (participant_id >= 0) qos.wire_protocol().participant_id = participant_id;
  participant_ = factory->create_participant(domain, qos);
  if (!participant_ && participant_id >= 0) {  // that id is taken: the first free one then
    qos.wire_protocol().participant_id = -1;
    participant_ = factory->create_participant(domain, qos);
  }
  if (!participant_) throw std::runtime_error("dds: cannot create the participant " + name);
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (!publisher_ || !subscriber_) throw std::runtime_error("dds: cannot create publisher/subscriber");
}

Participant::~Participant() {
  if (!participant_) return;
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

fdds::Topic* Participant::make_topic(const std::string& name, const std::string& type) {
  fdds::Topic* t = participant_->create_topic(name, type, fdds::TOPIC_QOS_DEFAULT);
  if (!t) throw std::runtime_error("dds: cannot create topic " + name);
  return t;
}

fdds::DataWriter* Participant::writer(fdds::Topic* topic, const std::string& profile,
                                      fdds::DataWriterListener* listener) {
  fdds::DataWriter* w = publisher_->create_datawriter_with_profile(topic, profile, listener);
  if (!w) throw std::runtime_error("dds: no writer profile '" + profile + "' for " +
                                   topic->get_name());
  return w;
}

fdds::DataReader* Participant::reader(fdds::Topic* topic, const std::string& profile,
                                      fdds::DataReaderListener* listener) {
  fdds::DataReader* r = subscriber_->create_datareader_with_profile(topic, profile, listener);
  if (!r) throw std::runtime_error("dds: no reader profile '" + profile + "' for " +
                                   topic->get_name());
  return r;
}

bool Participant::wait_for_readers(fdds::DataWriter* writer, int count,
                                   std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end && !g_stop.load()) {
    fdds::PublicationMatchedStatus status;
    writer->get_publication_matched_status(status);
    if (status.current_count >= count) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

}  // namespace echelon::dds
