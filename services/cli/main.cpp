// echelon: one executable, one subcommand per tool or service.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>

#include "../run/launcher.hpp"
#include "commands.hpp"
#include "echelon/common/error.hpp"
#include "echelon/common/log.hpp"
#include "echelon/version.hpp"

int main(int argc, char** argv) {
  // Started by `echelon run` or `echelon sweep`: never outlive it.
  if (echelon::run::launcher_gone()) return 130;
  CLI::App app{
      "echelon: leader-follower formation control of wheeled robots over DDS.\n"
      "Dynamics and fuzzy torque control after Alipour, Ghiasvand and Tarvirdizadeh (2017).",
      "echelon"};
  app.set_version_flag("--version", std::string("echelon ") + echelon::kVersion);
  app.require_subcommand(1);
  std::string log_level = "info";
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error or off")
      ->capture_default_str();
  // DDS Security for every participant of this process and of the services it starts
  // (docs/security.md): passed on as $ECHELON_SECURITY, which the services read.
  std::string security;
  app.add_option(
         "--security", security,
         "DDS Security: the folder deploy/security/make-pki.sh made (default: $ECHELON_SECURITY)")
      ->check(CLI::ExistingDirectory);
  app.parse_complete_callback([&] {
    echelon::log::init(log_level, "echelon");
    if (!security.empty())
      setenv("ECHELON_SECURITY", std::filesystem::absolute(security).string().c_str(), 1);
  });

  echelon::cli::add_simulate(app);
  echelon::cli::add_validate(app);
  echelon::cli::add_fis(app);
  echelon::cli::add_services(app);
  echelon::cli::add_operator(app);
  echelon::cli::add_mcap(app);
  echelon::cli::add_deploy(app);
  echelon::cli::add_keys(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const echelon::InputError& e) {
    std::fprintf(stderr, "echelon: error: %s\n", e.what());
    return 2;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "echelon: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "echelon: failed: %s\n", e.what());
    return 1;
  }
  return echelon::cli::exit_status();
}
