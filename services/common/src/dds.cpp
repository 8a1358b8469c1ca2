#include "echelon/common/dds.hpp"

#include "echelon/common/error.hpp"
#include "echelon/common/impaired_transport.hpp"
#include "echelon/common/log.hpp"

#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <algorithm>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/log/Log.hpp>

#include <unistd.h>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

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

std::string security_dir() {
  const char* env = std::getenv("ECHELON_SECURITY");
  return env ? env : "";
}

std::string security_identity(const std::string& participant_name) {
  static const std::string robot = "echelon.robot.";
  if (participant_name.rfind(robot, 0) == 0)
    return "robot_" + participant_name.substr(robot.size());
  for (const char* service : {"sim", "manager", "recorder"})
    if (participant_name == std::string("echelon.") + service) return service;
  return "operator";  // the operator's tools: formation, net, status, monitor, ros2-bridge, probes
}

std::string robot_partition(std::uint32_t robot_id) { return "robot_" + std::to_string(robot_id); }

std::string service_partition(const std::string& service) { return "service_" + service; }

std::string profiles_file(const std::string& flag) {
  if (!flag.empty()) return flag;
  if (const char* env = std::getenv("ECHELON_QOS"); env && *env) return env;
  return ECHELON_DEFAULT_QOS;
}

int late_participant_id(int nth) { return 50 + static_cast<int>((::getpid() % 40 + nth) % 50); }

std::uint32_t pick_domain() { return 1 + static_cast<std::uint32_t>(::getpid()) % 200; }

namespace {

// DDS Security (docs/security.md): the three builtin plugins, with the identity the
// participant's name says, from the folder deploy/security/make-pki.sh made.
void add_security(fdds::DomainParticipantQos& qos, const std::string& dir,
                  const std::string& name) {
  const std::string who = security_identity(name);
  const auto file = [&](const std::string& rel) {
    const auto path = std::filesystem::absolute(std::filesystem::path(dir) / rel);
    if (!std::filesystem::is_regular_file(path))
      throw InputError("--security " + dir + ": no " + rel + " (the identity of " + name +
                       "; deploy/security/make-pki.sh makes it)");
    return "file://" + path.string();
  };
  auto& props = qos.properties().properties();
  const auto set = [&](const std::string& key, const std::string& value) {
    props.emplace_back(key, value);
  };
  set("dds.sec.auth.plugin", "builtin.PKI-DH");
  set("dds.sec.auth.builtin.PKI-DH.identity_ca", file("identity_ca.pem"));
  set("dds.sec.auth.builtin.PKI-DH.identity_certificate", file(who + "/cert.pem"));
  set("dds.sec.auth.builtin.PKI-DH.private_key", file(who + "/key.pem"));
  set("dds.sec.access.plugin", "builtin.Access-Permissions");
  set("dds.sec.access.builtin.Access-Permissions.permissions_ca", file("permissions_ca.pem"));
  set("dds.sec.access.builtin.Access-Permissions.governance", file("governance.p7s"));
  set("dds.sec.access.builtin.Access-Permissions.permissions", file(who + "/permissions.p7s"));
  set("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
  // Over UDP only: with the shared-memory transport, Fast DDS 2.9.1 lost the match of some
  // pairs of endpoints for good in 9 of 30 secure starts here (two robots that never
  // authenticated each other), over UDP in none of 14 (docs/security.md).
  if (qos.transport().use_builtin_transports)
    throw InputError(
        "--security: the QoS profile uses the library's built-in transports (shared memory "
        "among them); a secure participant needs a profile that declares its own "
        "(useBuiltinTransports false, as deploy/qos/loopback.xml does)");
  auto& transports = qos.transport().user_transports;
  transports.erase(
      std::remove_if(
          transports.begin(), transports.end(),
          [](const auto& t) {
            return std::dynamic_pointer_cast<eprosima::fastdds::rtps::SharedMemTransportDescriptor>(
                       t) != nullptr;
          }),
      transports.end());
}

// The project's participant profile: never the library's default.
fdds::DomainParticipantQos participant_qos(const std::string& file, const std::string& name,
                                           bool plain = false) {
  // The library's own log, for a diagnosis: ECHELON_FASTDDS_LOG=warning or info (default: its
  // errors only).
  if (const char* level = std::getenv("ECHELON_FASTDDS_LOG")) {
    const std::string l = level;
    fdds::Log::SetVerbosity(l == "info"      ? fdds::Log::Kind::Info
                            : l == "warning" ? fdds::Log::Kind::Warning
                                             : fdds::Log::Kind::Error);
  }
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  // Each file once per process: loading it again rewrites the library's table of profiles,
  // which the other participants of the process (echelon robots) read as they make their
  // readers and writers (seen: a profile's type "not registered", and a crash).
  {
    static std::mutex loading;
    static std::set<std::string> loaded;
    std::lock_guard<std::mutex> lock(loading);
    if (!loaded.count(file)) {
      if (factory->load_XML_profiles_file(file) != ReturnCode::RETCODE_OK)
        throw std::runtime_error("dds: cannot load the QoS profiles file " + file);
      loaded.insert(file);
    }
  }
  fdds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile("echelon.participant", qos) !=
      ReturnCode::RETCODE_OK)
    throw std::runtime_error("dds: " + file + " has no participant profile 'echelon.participant'");
  qos.name(name);
  if (const std::string dir = security_dir(); !dir.empty() && !plain) add_security(qos, dir, name);
  return qos;
}

// Says so when a participant failed to authenticate: another CA, no security, a bad
// certificate (a discovered participant is not yet a trusted one).
class AuthenticationLog : public fdds::DomainParticipantListener {
 public:
  void onParticipantAuthentication(
      fdds::DomainParticipant* p,
      eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) override {
    std::ostringstream guid;
    guid << info.guid;
    if (info.status ==
        eprosima::fastrtps::rtps::ParticipantAuthenticationInfo::AUTHORIZED_PARTICIPANT)
      log::debug("dds: {}: participant {} authenticated", p->get_qos().name().to_string(),
                 guid.str());
    else
      log::warn("dds: {}: an unauthorized participant ({}) was refused",
                p->get_qos().name().to_string(), guid.str());
  }
  void on_publisher_discovery(fdds::DomainParticipant*,
                              eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override;
};
// Whom each discovered writer speaks for: its partition of its own (robot_<id>, service_<name>;
// security only: the listener below is set on secure participants).
class WriterOwners {
 public:
  // Runs on the library's discovery thread, before access control has checked the writer's
  // partitions: whatever a peer names there must not throw. A writer of what a participant says
  // of itself is in exactly one such partition; anything else speaks for no one.
  void discovered(const eprosima::fastrtps::rtps::GUID_t& guid,
                  const std::vector<std::string>& partitions) {
    std::optional<std::string> owner;
    int own = 0;
    for (const auto& name : partitions)
      if (name.rfind("robot_", 0) == 0 || name.rfind("service_", 0) == 0) {
        ++own;
        owner = name;
      }
    if (own != 1) owner.reset();
    std::lock_guard<std::mutex> lock(mutex_);
    owner_of_[guid] = std::move(owner);
  }
  bool admits(const fdds::InstanceHandle_t& writer, const std::string& claimed, const char* what,
              const std::string& claim) {
    eprosima::fastrtps::rtps::GUID_t guid;
    eprosima::fastrtps::rtps::iHandle2GUID(guid, writer);
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = owner_of_.find(guid);
    // A writer not discovered yet: a sample can come in before the discovery callback has run
    // (dropping it would lose a lockstep tick). A forger's writer is discovered like any other,
    // and checked from then on.
    if (it == owner_of_.end() || it->second == claimed) return true;
    ++forged_;
    if (warned_.insert(guid).second) {
      std::ostringstream who;
      who << guid;
      log::warn(
          "dds: dropped {} {} from writer {} ({}): a participant speaks only for itself, in "
          "its own partition (counted; logged once per writer)",
          what, claim, who.str(), it->second ? "in " + *it->second : "in no partition of its own");
    }
    return false;
  }
  std::uint64_t forged() {
    std::lock_guard<std::mutex> lock(mutex_);
    return forged_;
  }

 private:
  std::mutex mutex_;
  std::map<eprosima::fastrtps::rtps::GUID_t, std::optional<std::string>> owner_of_;
  std::set<eprosima::fastrtps::rtps::GUID_t> warned_;
  std::uint64_t forged_ = 0;
};
WriterOwners g_writer_owners;

void AuthenticationLog::on_publisher_discovery(
    fdds::DomainParticipant*, eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) {
  using Status = eprosima::fastrtps::rtps::WriterDiscoveryInfo::DISCOVERY_STATUS;
  if (info.status != Status::DISCOVERED_WRITER && info.status != Status::CHANGED_QOS_WRITER) return;
  try {
    g_writer_owners.discovered(info.info.guid(), info.info.m_qos.m_partition.names());
  } catch (const std::exception& e) {  // (out of memory: never into the library's thread)
    log::error("dds: a discovered writer's partitions could not be recorded: {}", e.what());
  }
}

AuthenticationLog g_authentication_log;

// The names of the participants a probe hears. Fast DDS reports a participant when its first
// announcement comes, before any authentication: under security only those that then
// authenticate (with the fleet's CAs) count, so that a stranger cannot make a domain look busy by
// its name alone.
class DiscoveryLog : public fdds::DomainParticipantListener {
 public:
  explicit DiscoveryLog(bool secure) : secure_(secure) {}
  void on_participant_discovery(
      fdds::DomainParticipant*,
      eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    if (info.status != eprosima::fastrtps::rtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT)
      return;
    std::lock_guard<std::mutex> lock(mutex_);
    name_of_[info.info.m_guid] = info.info.m_participantName.to_string();
  }
  void onParticipantAuthentication(
      fdds::DomainParticipant*,
      eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) override {
    if (info.status !=
        eprosima::fastrtps::rtps::ParticipantAuthenticationInfo::AUTHORIZED_PARTICIPANT)
      return;
    std::lock_guard<std::mutex> lock(mutex_);
    authenticated_.insert(info.guid);
  }
  std::set<std::string> names() {
    std::lock_guard<std::mutex> lock(mutex_);
    std::set<std::string> names;
    for (const auto& [guid, name] : name_of_)
      if (!secure_ || authenticated_.count(guid)) names.insert(name);
    return names;
  }

 private:
  const bool secure_;
  std::mutex mutex_;
  std::map<eprosima::fastrtps::rtps::GUID_t, std::string> name_of_;
  std::set<eprosima::fastrtps::rtps::GUID_t> authenticated_;
};

}  // namespace

bool sent_from(const fdds::InstanceHandle_t& writer, const std::string& owner_partition,
               const char* what, const std::string& claim) {
  static const bool secure = !security_dir().empty();
  return !secure || g_writer_owners.admits(writer, owner_partition, what, claim);
}

std::uint64_t forged_samples() { return g_writer_owners.forged(); }

std::set<std::string> participants_on(std::uint32_t domain, const std::string& file,
                                      std::chrono::milliseconds listen,
                                      const std::function<bool(const std::string&)>& enough) {
  DiscoveryLog log(!security_dir().empty());  // outlives the participant
  fdds::DomainParticipantQos qos = participant_qos(file, "echelon.probe");
  qos.wire_protocol().participant_id = late_participant_id();
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipant* p = factory->create_participant(domain, qos, &log);
  if (!p) {
    qos.wire_protocol().participant_id = -1;
    p = factory->create_participant(domain, qos, &log);
  }
  if (!p)
    throw std::runtime_error("dds: cannot create a participant on domain " +
                             std::to_string(domain));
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
                         std::shared_ptr<WireImpairment> wire, int participant_id, bool plain) {
  // Several agents of one process (echelon robots) create theirs at once; the library's XML
  // profiles, loaded again for each, are not made for that.
  static std::mutex creating;
  std::lock_guard<std::mutex> lock(creating);
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos qos = participant_qos(file, name, plain);
  if (wire) impair_transports(qos, std::move(wire));
  if (participant_id >= 0) qos.wire_protocol().participant_id = participant_id;
  // Only the authentication callback: the other events go to the entities' own listeners.
  const auto mask = fdds::StatusMask::none();
  fdds::DomainParticipantListener* listener =
      security_dir().empty() || plain ? nullptr : &g_authentication_log;
  participant_ = factory->create_participant(domain, qos, listener, mask);
  if (!participant_ && participant_id >= 0) {  // that id is taken: the first free one then
    qos.wire_protocol().participant_id = -1;
    participant_ = factory->create_participant(domain, qos, listener, mask);
  }
  if (!participant_)
    throw std::runtime_error("dds: cannot create the participant " + name +
                             (security_dir().empty()
                                  ? ""
                                  : " (with --security " + security_dir() +
                                        ": are its certificate and permissions valid, and signed "
                                        "by the folder's CAs?)"));
}

fdds::Publisher* Participant::publisher(const std::string& partition) {
  auto& pub = publishers_[partition];
  if (!pub) {
    fdds::PublisherQos q = fdds::PUBLISHER_QOS_DEFAULT;
    if (!partition.empty()) q.partition().push_back(partition.c_str());
    pub = participant_->create_publisher(q);
    if (!pub)
      throw std::runtime_error("dds: cannot create a publisher (partition '" + partition + "')");
  }
  return pub;
}

fdds::Subscriber* Participant::subscriber(const std::string& partition) {
  auto& sub = subscribers_[partition];
  if (!sub) {
    fdds::SubscriberQos q = fdds::SUBSCRIBER_QOS_DEFAULT;
    if (!partition.empty()) q.partition().push_back(partition.c_str());
    sub = participant_->create_subscriber(q);
    if (!sub)
      throw std::runtime_error("dds: cannot create a subscriber (partition '" + partition + "')");
  }
  return sub;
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
                                      fdds::DataWriterListener* listener,
                                      const std::string& partition) {
  fdds::DataWriter* w =
      publisher(partition)->create_datawriter_with_profile(topic, profile, listener);
  if (!w)
    throw std::runtime_error(
        "dds: no writer of " + topic->get_name() + " (profile '" + profile + "'" +
        (partition.empty() ? "" : ", partition " + partition) + ")" +
        (security_dir().empty() ? "" : ": or the permissions do not grant it"));
  return w;
}

fdds::DataReader* Participant::reader(fdds::Topic* topic, const std::string& profile,
                                      fdds::DataReaderListener* listener,
                                      const std::string& partition) {
  fdds::DataReader* r =
      subscriber(partition)->create_datareader_with_profile(topic, profile, listener);
  if (!r)
    throw std::runtime_error(
        "dds: no reader of " + topic->get_name() + " (profile '" + profile + "'" +
        (partition.empty() ? "" : ", partition " + partition) + ")" +
        (security_dir().empty() ? "" : ": or the permissions do not grant it"));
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
