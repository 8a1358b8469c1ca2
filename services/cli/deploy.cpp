// echelon deploy compose SCENARIO --out DIR: a folder docker-compose runs the scenario from,
// one container per service (docs/deployment.md).
#include <CLI/CLI.hpp>

#include <memory>

#include "commands.hpp"
#include "compose.hpp"
#include "echelon/common/dds.hpp"

namespace echelon::cli {

void add_deploy(CLI::App& app) {
  auto* deploy = app.add_subcommand("deploy", "Deployment files (docs/deployment.md)");
  deploy->require_subcommand(1);
  auto o = std::make_shared<deploy::ComposeOptions>();
  auto* compose = deploy->add_subcommand(
      "compose",
      "a compose folder: one container per service (simulator, manager, recorder, each "
      "robot, a discovery server), the resolved scenario, the QoS profiles, results/");
  compose->add_option("scenario", o->scenario, "scenario file (YAML)")
      ->required()
      ->check(CLI::ExistingFile);
  compose->add_option("--out", o->out, "the folder to write")->required();
  compose
      ->add_option("--network", o->network,
                   "host: every container on the host's network and IPC (loopback, shared "
                   "memory); bridge: a network of their own, an address each, UDP only")
      ->capture_default_str();
  compose
      ->add_option("--discovery", o->discovery,
                   "bridge: peers or server (a discovery server container)")
      ->capture_default_str();
  compose->add_option("--image", o->image, "the image (deploy/image/build.sh)")
      ->capture_default_str();
  compose->add_option("--subnet", o->subnet, "bridge: the network's /24 (.1 is its gateway)")
      ->capture_default_str();
  compose->add_option("--domain", o->domain, "DDS domain id")
      ->check(CLI::Range(0u, dds::kMaxDomain))
      ->capture_default_str();
  compose->add_option("--qos", o->qos, "the profiles the containers' are made from");
  compose->add_option("--seed", o->seed, "replace the scenario's seed");
  compose->add_flag("--mcap", o->mcap, "the recorder also writes run.mcap");
  compose
      ->add_option("--security", o->security,
                   "DDS Security: a folder of deploy/security/make-pki.sh; each container mounts "
                   "its own identity only")
      ->check(CLI::ExistingDirectory);
  compose->add_option("--services-log-level", o->log_level, "the containers' --log-level")
      ->capture_default_str();
  compose->callback([o] {
    if (o->security.empty())
      o->security = dds::security_dir();  // echelon --security DIR deploy ...
    deploy::write_compose(*o);
  });
}

}  // namespace echelon::cli
