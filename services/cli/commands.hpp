// Each subcommand of `echelon` registers itself on the application; its callback runs it.
#pragma once

namespace CLI {
class App;
}

namespace echelon::cli {

// The status main() returns once the chosen subcommand has run (0 unless it says otherwise).
int exit_status();
void set_exit_status(int status);

void add_simulate(CLI::App& app);
void add_validate(CLI::App& app);
void add_fis(CLI::App& app);
void add_services(CLI::App& app);
void add_operator(CLI::App& app);
void add_mcap(CLI::App& app);
void add_deploy(CLI::App& app);
void add_keys(CLI::App& app);

}  // namespace echelon::cli
