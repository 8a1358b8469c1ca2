#include "compose.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <tuple>
#include <vector>

#include "echelon/common/dds.hpp"
#include "echelon/common/error.hpp"
#include "echelon/common/hosts.hpp"
#include "echelon/common/log.hpp"
#include "echelon/common/scenario.hpp"

namespace echelon::deploy {

namespace fs = std::filesystem;

namespace {

// Where the folder is mounted in every container.
constexpr const char* kMount = "/echelon";

struct Service {
  std::string name;  // the compose service: sim, manager, recorder, robot-N, discovery-server
  std::vector<std::string> command;
  std::string profile;  // the profiles file, relative to the folder
  std::string address;  // bridge only
  bool writes_results = false;
};

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string list(const std::vector<std::string>& items) {
  std::string out = "[";
  for (std::size_t i = 0; i < items.size(); ++i) out += (i ? ", " : "") + quoted(items[i]);
  return out + "]";
}

// The resolved scenario names its rules and formations by absolute paths of this machine: the
// folder gets copies, named relative to the scenario file (as in the container). Edited as a
// tree (yaml-cpp keeps every scalar's text, so the numbers reload to the same bits).
std::string self_contained(const std::string& yaml, const std::string& source,
                           const std::string& out) {
  YAML::Node root = YAML::Load(yaml);
  struct Copy {
    YAML::Node entry;
    fs::path from, to;
    const char* folder;
  };
  std::vector<Copy> copies;
  for (const auto& [section, key, folder] :
       {std::tuple<const char*, const char*, const char*>{"controllers", "rules_dir", "rules"},
        {"formation", "shapes_dir", "formations"}}) {
    YAML::Node entry = root[section][key];
    if (!entry.IsScalar())
      throw InputError(source + ": the resolved scenario has no " + section + "." + key +
                       " (cannot make the deployment folder)");
    copies.push_back({entry, fs::weakly_canonical(entry.as<std::string>()),
                      fs::weakly_canonical(fs::path(out) / folder), folder});
  }
  // Every check before anything is written: the copy replaces the folder, so never the source
  // itself, nor a folder holding it.
  const auto inside = [](const fs::path& a, const fs::path& b) {
    const auto [end, _] = std::mismatch(b.begin(), b.end(), a.begin(), a.end());
    return end == b.end();
  };
  for (const auto& c : copies)
    if (inside(c.from, c.to) || inside(c.to, c.from))
      throw InputError("--out " + out + ": its " + c.folder +
                       "/ would replace the scenario's own " + c.from.string() +
                       ": give another folder");
  fs::create_directories(out);
  for (auto& c : copies) {
    fs::remove_all(c.to);
    fs::copy(c.from, c.to, fs::copy_options::recursive);
    c.entry = c.folder;
  }
  YAML::Emitter text;
  text << root;
  return std::string("# resolved from ") + source + ", for a compose folder\n" + text.c_str() +
         "\n";
}

}  // namespace

void write_compose(const ComposeOptions& o) {
  if (o.network != "host" && o.network != "bridge")
    throw InputError("--network: '" + o.network + "' is not host or bridge");
  if (o.discovery != "peers" && o.discovery != "server")
    throw InputError("--discovery: '" + o.discovery + "' is not peers or server");
  if (o.network == "host" && o.discovery == "server")
    throw InputError(
        "--discovery server goes with --network bridge (on the host network, every "
        "participant finds the others on loopback)");
  if (!std::regex_match(
          o.subnet,
          std::regex(
              "(25[0-5]|2[0-4][0-9]|1?[0-9]?[0-9])(\\.(25[0-5]|2[0-4][0-9]|1?[0-9]?[0-9])){2}")))
    throw InputError("--subnet: '" + o.subnet +
                     "' is not the first three numbers of an IPv4 /24 (10.78.0)");
  if (!o.security.empty() && o.discovery == "server")
    throw InputError(
        "--security with --discovery server: Fast DDS 2.9 has no secure discovery "
        "server (it came in 2.10); use --discovery peers");
  const fs::path security =
      o.security.empty() ? fs::path() : fs::absolute(o.security).lexically_normal();
  if (!security.empty())
    for (const char* f : {"identity_ca.pem", "permissions_ca.pem", "governance.p7s"})
      if (!fs::is_regular_file(security / f))
        throw InputError("--security " + o.security + ": no " + f +
                         " (deploy/security/make-pki.sh makes it)");
  const Scenario original = load_scenario(o.scenario, o.seed);
  if (const auto why = too_large_for_dds(original)) throw InputError(o.scenario + ": " + *why);
  const std::string scenario_file = (fs::path(o.out) / "scenario.yaml").string();
  if (fs::exists(scenario_file) && fs::equivalent(scenario_file, o.scenario))
    throw InputError("--out " + o.out +
                     ": its scenario.yaml is the scenario given: give another folder");
  const std::string text = self_contained(original.resolved_yaml, o.scenario, o.out);
  fs::create_directories(fs::path(o.out) / "results");
  fs::create_directories(fs::path(o.out) / "qos");
  {
    std::ofstream f(scenario_file);
    f << text;
    if (!f) throw InputError(scenario_file + ": cannot write");
  }
  const Scenario sc = load_scenario(scenario_file);  // it must load as the containers will

  const std::string mount = kMount;
  const auto common = [&](const std::string& command) {
    return std::vector<std::string>{"--log-level",
                                    o.log_level,
                                    command,
                                    "--scenario",
                                    mount + "/scenario.yaml",
                                    "--domain",
                                    std::to_string(o.domain)};
  };
  std::vector<Service> services;
  services.push_back({"recorder", common("record"), "", "", true});
  services.back().command.insert(services.back().command.end(), {"--out", mount + "/results"});
  if (o.mcap) services.back().command.push_back("--mcap");
  services.push_back({"manager", common("manager"), "", "", false});
  for (const auto& r : sc.run.robots) {
    services.push_back({"robot-" + std::to_string(r.id), common("robot"), "", "", false});
    services.back().command.insert(services.back().command.end(), {"--id", std::to_string(r.id)});
  }
  services.push_back({"sim", common("sim"), "", "", true});
  services.back().command.insert(services.back().command.end(),
                                 {"--checkpoint", mount + "/results"});

  const std::string base = dds::profiles_file(o.qos);
  if (o.network == "host") {
    // One profile for all: loopback and shared memory, as on one host (ipc: host below).
    fs::copy_file(base, fs::path(o.out) / "qos" / "profiles.xml",
                  fs::copy_options::overwrite_existing);
    for (auto& s : services) s.profile = "qos/profiles.xml";
  } else {
    // Each container is a host on the fleet's network: the host profiles of `echelon run
    // --hosts` (UDP on its own address only), written from a host file of one host each.
    HostsFile hosts;
    hosts.file = "echelon deploy compose";
    hosts.discovery = o.discovery == "server" ? Discovery::kServer : Discovery::kPeers;
    int last = 1;  // .1 is the network's gateway
    for (auto& s : services) {
      s.address = o.subnet + "." + std::to_string(++last);
      Host h{s.name, s.address, {}, {}, {}};
      hosts.hosts.push_back(h);
    }
    if (hosts.discovery == Discovery::kServer) {
      Host h{"discovery-server",
             o.subnet + "." + std::to_string(++last),
             {},
             {"discovery_server"},
             {}};
      hosts.hosts.push_back(h);
    }
    for (const auto& [name, file] :
         write_host_profiles(hosts, base, (fs::path(o.out) / "qos").string()))
      for (auto& s : services)
        if (s.name == name) s.profile = "qos/" + fs::path(file).filename().string();
    if (hosts.discovery == Discovery::kServer) {
      // (its container runs the server alone, from discovery_server.xml)
      fs::remove(fs::path(o.out) / "qos" / "discovery-server.xml");
      services.push_back(
          {"discovery-server", {}, "qos/discovery_server.xml", hosts.hosts.back().address, false});
    }
  }

  std::ostringstream y;
  y << "# Written by echelon deploy compose from " << o.scenario << " (" << o.network << " network"
    << (o.network == "bridge" ? ", discovery by " + o.discovery : std::string()) << ").\n"
    << "# docker-compose up (or docker compose up) in this folder; results in results/.\n"
    << "# The image: deploy/image/build.sh (docs/deployment.md).\n"
    << "version: \"3.7\"\n"
    << "services:\n";
  for (const auto& s : services) {
    y << "  " << s.name << ":\n"
      << "    image: " << quoted(o.image) << "\n";
    if (s.name == "discovery-server") {
      y << "    entrypoint: [\"fast-discovery-server\"]\n"
        << "    command: " << list({"-x", mount + "/" + s.profile}) << "\n";
    } else {
      auto command = s.command;
      command.insert(command.end(), {"--qos", mount + "/" + s.profile});
      y << "    command: " << list(command) << "\n";
    }
    y << "    volumes:\n"
      << "      - \"./scenario.yaml:" << mount << "/scenario.yaml:ro\"\n"
      << "      - \"./rules:" << mount << "/rules:ro\"\n"
      << "      - \"./formations:" << mount << "/formations:ro\"\n"
      << "      - \"./qos:" << mount << "/qos:ro\"\n";
    if (s.writes_results) y << "      - \"./results:" << mount << "/results\"\n";
    if (!security.empty() && s.name != "discovery-server") {
      // Its own key and nobody else's (the identity its participant's name maps to).
      const std::string participant = s.name.rfind("robot-", 0) == 0
                                          ? "echelon.robot." + s.name.substr(6)
                                          : "echelon." + s.name;
      const std::string who = dds::security_identity(participant);
      if (!fs::is_directory(security / who))
        throw InputError("--security " + o.security + ": no identity " + who +
                         " (make-pki.sh OUT with the robot ids)");
      for (const char* f : {"identity_ca.pem", "permissions_ca.pem", "governance.p7s"})
        y << "      - \"" << (security / f).string() << ":" << mount << "/security/" << f
          << ":ro\"\n";
      y << "      - \"" << (security / who).string() << ":" << mount << "/security/" << who
        << ":ro\"\n"
        << "    environment:\n"
        << "      ECHELON_SECURITY: " << mount << "/security\n";
    }
    // A stopped service stops for good: restarts are the launcher's (echelon run), which
    // adds --resume; compose would start the same command again.
    y << "    restart: \"no\"\n"
      << "    stop_grace_period: 10s\n";
    if (o.network == "host") {
      // Shared memory between containers needs both the host's network and its IPC namespace
      // (with the network alone topics are discovered but no data arrives); the segments are
      // then in the host's /dev/shm (4 MiB per participant, deploy/qos/loopback.xml).
      y << "    network_mode: host\n"
        << "    ipc: host\n";
    } else {
      y << "    networks:\n"
        << "      fleet:\n"
        << "        ipv4_address: " << s.address << "\n";
    }
  }
  if (o.network == "bridge") {
    y << "networks:\n"
      << "  fleet:\n"
      << "    driver: bridge\n"
      << "    ipam:\n"
      << "      config:\n"
      << "        - subnet: " << o.subnet << ".0/24\n";
  }
  const std::string compose = (fs::path(o.out) / "docker-compose.yml").string();
  std::ofstream f(compose);
  f << y.str();
  if (!f) throw InputError(compose + ": cannot write");
  log::info("{}: {} containers ({} network); docker-compose up in {}", compose, services.size(),
            o.network, o.out);
}

}  // namespace echelon::deploy
