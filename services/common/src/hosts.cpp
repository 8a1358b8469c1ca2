#include "echelon/common/hosts.hpp"

#include <arpa/inet.h>
#include <tinyxml2.h>

#include <algorithm>
#include <filesystem>
#include <regex>

#include "echelon/common/error.hpp"
#include "echelon/common/service.hpp"
#include "yaml_reader.hpp"

namespace echelon {

namespace fs = std::filesystem;
using yaml::Reader;

namespace {

const std::vector<std::string> kServices{"sim", "manager", "recorder", "discovery_server"};

std::vector<std::string> strings(Reader& r, const YAML::Node& list, const std::string& key) {
  std::vector<std::string> out;
  if (!list.IsDefined()) return out;
  if (!list.IsSequence()) {
    r.problem(list, key, "must be a list");
    return out;
  }
  for (std::size_t i = 0; i < list.size(); ++i) {
    if (!list[i].IsScalar() || list[i].Scalar().empty())
      r.problem(list[i], key + "[" + std::to_string(i) + "]", "must be a non-empty string");
    else
      out.push_back(list[i].Scalar());
  }
  return out;
}

}  // namespace

const Host& HostsFile::host_of(const std::string& service) const {
  for (const auto& h : hosts)
    if (std::find(h.services.begin(), h.services.end(), service) != h.services.end()) return h;
  throw InputError(file + ": no host runs the " + service);
}

const Host& HostsFile::host_of_robot(std::uint32_t id) const {
  for (const auto& h : hosts)
    if (std::find(h.robots.begin(), h.robots.end(), id) != h.robots.end()) return h;
  throw InputError(file + ": no host runs robot " + std::to_string(id));
}

HostsFile load_hosts(const std::string& path, const std::vector<std::uint32_t>& robot_ids) {
  const YAML::Node root = yaml::load_yaml(path);
  Reader r(path);
  r.only(root, "", {"discovery", "discovery_port", "hosts"});
  HostsFile out;
  out.file = path;
  const std::string discovery = r.text(root, "", "discovery", std::string("peers"));
  if (discovery == "server")
    out.discovery = Discovery::kServer;
  else if (discovery != "peers")
    r.problem(root["discovery"], "discovery", "must be peers or server");
  out.server_port =
      static_cast<std::uint16_t>(r.whole(root, "", "discovery_port", 65535, 11811, 1024));

  const YAML::Node hosts = r.child(root, "", "hosts", true);
  if (hosts.IsDefined() && (!hosts.IsMap() || hosts.size() == 0))
    r.problem(hosts, "hosts", "must map host names to their address, services and robots");
  std::map<std::string, std::string> service_host;  // service -> host
  std::map<std::uint32_t, std::string> robot_host;
  std::map<std::string, std::string> address_host;
  if (hosts.IsDefined() && hosts.IsMap()) {
    for (const auto& kv : hosts) {
      Host h;
      h.name = Reader::scalar(kv.first);
      const std::string key = "hosts." + h.name;
      const YAML::Node n = kv.second;
      // The name becomes a file name (<host>.xml) and a log word.
      if (!std::regex_match(h.name, std::regex("[A-Za-z0-9][A-Za-z0-9_.-]{0,62}")))
        r.problem(kv.first, key, "a host name is letters, digits, '_', '.' and '-'");
      else if (h.name == "discovery_server")
        r.problem(kv.first, key, "is the name of the server's own profile: choose another");
      if (!n.IsMap()) {
        r.problem(n, key,
                  "must be a mapping (address, services, robots, robots_per_process, exec)");
        continue;
      }
      r.only(n, key, {"address", "services", "robots", "robots_per_process", "exec"});
      // (0 when absent: the run's --robots-per-process.)
      h.robots_per_process = static_cast<int>(
          r.whole(n, key, "robots_per_process", service::kMaxAgentsPerProcess, 0, 1));
      h.address = r.text(n, key, "address");
      in_addr parsed{};
      if (h.address.empty() && n["address"].IsDefined()) {
        r.problem(n["address"], key + ".address", "must be an IPv4 address");
      } else if (!h.address.empty()) {
        if (inet_pton(AF_INET, h.address.c_str(), &parsed) != 1 || parsed.s_addr == 0)
          r.problem(n["address"], key + ".address",
                    "'" + h.address + "' is not an IPv4 address of an interface");
        else if (const auto [at, fresh] = address_host.emplace(h.address, h.name); !fresh)
          r.problem(n["address"], key + ".address", "also the address of host " + at->second);
      }
      h.exec = strings(r, yaml::at(n, "exec"), key + ".exec");
      h.services = strings(r, yaml::at(n, "services"), key + ".services");
      for (const auto& s : h.services) {
        if (std::find(kServices.begin(), kServices.end(), s) == kServices.end())
          r.problem(n["services"], key + ".services",
                    "unknown service '" + s + "' (sim, manager, recorder, discovery_server)");
        else if (const auto [at, fresh] = service_host.emplace(s, h.name); !fresh)
          r.problem(n["services"], key + ".services", s + " is already on host " + at->second);
      }
      const YAML::Node robots = yaml::at(n, "robots");
      if (robots.IsDefined() && !robots.IsSequence())
        r.problem(robots, key + ".robots", "must be a list of robot ids");
      for (std::size_t i = 0; robots.IsSequence() && i < robots.size(); ++i) {
        const std::string at_key = key + ".robots[" + std::to_string(i) + "]";
        std::uint32_t id = 0;
        try {
          const double v = robots[i].as<double>();
          if (v < 0 || v > 4294967295.0 || v != std::floor(v))
            throw YAML::Exception(YAML::Mark(), "");
          id = static_cast<std::uint32_t>(v);
        } catch (const YAML::Exception&) {
          r.problem(robots[i], at_key, "must be a robot id");
          continue;
        }
        if (std::find(robot_ids.begin(), robot_ids.end(), id) == robot_ids.end())
          r.problem(robots[i], at_key,
                    "robot " + std::to_string(id) + " is not a robot of the scenario");
        else if (const auto [at, fresh] = robot_host.emplace(id, h.name); !fresh)
          r.problem(robots[i], at_key,
                    "robot " + std::to_string(id) + " is already on host " + at->second);
        else
          h.robots.push_back(id);
      }
      out.hosts.push_back(std::move(h));
    }
  }
  if (hosts.IsDefined() && hosts.IsMap() && hosts.size() > 0) {
    for (const auto& s : kServices) {
      const bool wanted = s != "discovery_server" || out.discovery == Discovery::kServer;
      if (wanted && !service_host.count(s)) r.problem(hosts, "hosts", "no host runs the " + s);
      if (!wanted && service_host.count(s))
        r.problem(hosts, "hosts." + service_host[s] + ".services",
                  "a discovery_server needs discovery: server");
    }
    for (const auto id : robot_ids)
      if (!robot_host.count(id))
        r.problem(hosts, "hosts", "no host runs robot " + std::to_string(id));
  }
  r.throw_if_any();
  return out;
}

namespace {

using tinyxml2::XMLDocument;
using tinyxml2::XMLElement;

XMLElement* add(XMLDocument& doc, XMLElement* parent, const char* name,
                const std::string& text = "") {
  XMLElement* e = doc.NewElement(name);
  if (!text.empty()) e->SetText(text.c_str());
  parent->InsertEndChild(e);
  return e;
}

void add_locator(XMLDocument& doc, XMLElement* list, const std::string& address, int port) {
  XMLElement* udp = add(doc, add(doc, list, "locator"), "udpv4");
  add(doc, udp, "address", address);
  if (port) add(doc, udp, "port", std::to_string(port));
}

// One UDPv4 transport on the host's address: no shared memory (between hosts there is none,
// and the namespaces that stand for hosts in the tests share /dev/shm, which would carry the
// data past the network under test).
void host_transport(XMLDocument& doc, XMLElement* descriptors, const std::string& address) {
  XMLElement* t = add(doc, descriptors, "transport_descriptor");
  add(doc, t, "transport_id", "echelon_host_udp");
  add(doc, t, "type", "UDPv4");
  add(doc, add(doc, t, "interfaceWhiteList"), "address", address);
  // Initial peers are probed on participant ids 0..99 of each address (a host may run many).
  add(doc, t, "maxInitialPeersRange", "100");
}

void uses_host_transport(XMLDocument& doc, XMLElement* rtps) {
  for (const char* name : {"userTransports", "useBuiltinTransports"})
    if (XMLElement* old = rtps->FirstChildElement(name)) rtps->DeleteChild(old);
  XMLElement* user = doc.NewElement("userTransports");
  add(doc, user, "transport_id", "echelon_host_udp");
  rtps->InsertFirstChild(user);
  XMLElement* builtin = doc.NewElement("useBuiltinTransports");
  builtin->SetText("false");
  rtps->InsertAfterChild(user, builtin);
}

void strip_comments(tinyxml2::XMLNode* node) {
  for (tinyxml2::XMLNode* child = node->FirstChild(); child;) {
    tinyxml2::XMLNode* next = child->NextSibling();
    if (child->ToComment())
      node->DeleteChild(child);
    else
      strip_comments(child);
    child = next;
  }
}

void save(XMLDocument& doc, const std::string& file) {
  if (doc.SaveFile(file.c_str()) != tinyxml2::XML_SUCCESS)
    throw InputError(file + ": cannot write");
}

}  // namespace

std::map<std::string, std::string> write_host_profiles(const HostsFile& hosts,
                                                       const std::string& base,
                                                       const std::string& dir) {
  fs::create_directories(dir);
  const Host* server =
      hosts.discovery == Discovery::kServer ? &hosts.host_of("discovery_server") : nullptr;
  std::map<std::string, std::string> files;
  for (const auto& h : hosts.hosts) {
    XMLDocument doc;
    if (doc.LoadFile(base.c_str()) != tinyxml2::XML_SUCCESS)
      throw InputError(base + ": not a readable XML profiles file (" + doc.ErrorStr() + ")");
    XMLElement* profiles =
        doc.RootElement() ? doc.RootElement()->FirstChildElement("profiles") : nullptr;
    XMLElement* participant = profiles ? profiles->FirstChildElement("participant") : nullptr;
    while (participant && std::string(participant->Attribute("profile_name")
                                          ? participant->Attribute("profile_name")
                                          : "") != "echelon.participant")
      participant = participant->NextSiblingElement("participant");
    XMLElement* rtps = participant ? participant->FirstChildElement("rtps") : nullptr;
    if (!rtps)
      throw InputError(
          base +
          ": no <participant profile_name=\"echelon.participant\"> with <rtps> to adapt to host " +
          h.name);

    // The base's comments describe the base (loopback, shared memory): not this host's file.
    strip_comments(&doc);
    // The base's transports go (loopback and shared memory); the host's UDP comes instead.
    if (XMLElement* old = profiles->FirstChildElement("transport_descriptors"))
      profiles->DeleteChild(old);
    XMLElement* descriptors = doc.NewElement("transport_descriptors");
    profiles->InsertFirstChild(descriptors);
    host_transport(doc, descriptors, h.address);
    uses_host_transport(doc, rtps);

    XMLElement* builtin = rtps->FirstChildElement("builtin");
    if (!builtin) builtin = add(doc, rtps, "builtin");
    if (XMLElement* old = builtin->FirstChildElement("initialPeersList")) builtin->DeleteChild(old);
    XMLElement* discovery = builtin->FirstChildElement("discovery_config");
    if (!discovery) discovery = add(doc, builtin, "discovery_config");
    if (server) {
      // A client of the one server: it learns of the others' endpoints from the server only,
      // and talks to them directly.
      if (XMLElement* old = discovery->FirstChildElement("discoveryProtocol"))
        discovery->DeleteChild(old);
      XMLElement* protocol = doc.NewElement("discoveryProtocol");
      protocol->SetText("CLIENT");
      discovery->InsertFirstChild(protocol);
      XMLElement* list = doc.NewElement("discoveryServersList");
      discovery->InsertAfterChild(protocol, list);
      XMLElement* remote = add(doc, list, "RemoteServer");
      remote->SetAttribute("prefix", kDiscoveryServerPrefix);
      add_locator(doc, add(doc, remote, "metatrafficUnicastLocatorList"), server->address,
                  hosts.server_port);
    } else {
      XMLElement* peers = add(doc, builtin, "initialPeersList");
      for (const auto& other : hosts.hosts) add_locator(doc, peers, other.address, 0);
    }
    // After the XML declaration, which must come first.
    tinyxml2::XMLNode* declaration =
        doc.FirstChild() && doc.FirstChild()->ToDeclaration() ? doc.FirstChild() : nullptr;
    auto* note =
        doc.NewComment((" Generated by echelon from " + base + " and " + hosts.file + " for host " +
                        h.name + ": UDP on " + h.address + " only, " +
                        (server ? "a client of the discovery server on " + server->address + ":" +
                                      std::to_string(hosts.server_port)
                                : std::string("initial peers on every host")) +
                        ". ")
                           .c_str());
    if (declaration)
      doc.InsertAfterChild(declaration, note);
    else
      doc.InsertFirstChild(note);
    const std::string file = (fs::path(dir) / (h.name + ".xml")).string();
    save(doc, file);
    files[h.name] = file;
  }
  if (server) {
    XMLDocument doc;
    doc.InsertEndChild(doc.NewDeclaration());
    doc.InsertEndChild(doc.NewComment(
        (" The discovery server of " + hosts.file + " (fast-discovery-server -x this file). ")
            .c_str()));
    XMLElement* dds = doc.NewElement("dds");
    dds->SetAttribute("xmlns", "http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles");
    doc.InsertEndChild(dds);
    XMLElement* profiles = add(doc, dds, "profiles");
    host_transport(doc, add(doc, profiles, "transport_descriptors"), server->address);
    XMLElement* participant = add(doc, profiles, "participant");
    participant->SetAttribute("profile_name", "echelon.discovery_server");
    participant->SetAttribute("is_default_profile", "true");
    XMLElement* rtps = add(doc, participant, "rtps");
    add(doc, rtps, "name", "echelon.discovery_server");
    add(doc, rtps, "prefix", kDiscoveryServerPrefix);
    uses_host_transport(doc, rtps);
    XMLElement* builtin = add(doc, rtps, "builtin");
    XMLElement* discovery = add(doc, builtin, "discovery_config");
    add(doc, discovery, "discoveryProtocol", "SERVER");
    // A server that died and came back knows no client: each finds the new one once its lease
    // of the old one has run out and it pings again.
    add(doc, add(doc, discovery, "leaseDuration"), "sec", std::to_string(kDiscoveryServerLeaseS));
    add(doc, add(doc, discovery, "leaseAnnouncement"), "sec", "1");
    add_locator(doc, add(doc, builtin, "metatrafficUnicastLocatorList"), server->address,
                hosts.server_port);
    const std::string file = (fs::path(dir) / "discovery_server.xml").string();
    save(doc, file);
    files["discovery_server"] = file;
  }
  return files;
}

}  // namespace echelon
