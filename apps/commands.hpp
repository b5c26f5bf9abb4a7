#pragma once
// Command groups of the pinnpc CLI. Each command throws pinnpc::InputError on bad input
// (main prints it on one line and exits 2) and returns its exit code.
#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace pinnpc::cli {

// Sets the callback of `sub` so that it runs `fn` and stores its return as the exit code.
void set_command(CLI::App* sub, std::function<int()> fn);
// The exit code stored so far (a parent command's callback runs after its subcommand's).
int current_exit_code();
// The command line pinnpc was started with (argv).
const std::vector<std::string>& invocation();

void add_qp_commands(CLI::App& app);   // pinnpc qp solve | qp bench     (cmd_qp.cpp)
void add_sim_commands(CLI::App& app);  // pinnpc sim                     (cmd_sim.cpp)
void add_train_commands(CLI::App& app);  // pinnpc train | eval-model     (cmd_train.cpp, in pinnpc-train)
// pinnpc train | eval-model in pinnpc: exec pinnpc-train with the same arguments (train_forward.cpp).
void add_train_forwarders(CLI::App& app);
void add_data_commands(CLI::App& app);  // pinnpc datagen | data merge | data check (cmd_data.cpp)
void add_identify_commands(CLI::App& app);  // pinnpc identify          (cmd_identify.cpp)
void add_reproduce_commands(CLI::App& app);  // pinnpc reproduce | reproduce merge (cmd_reproduce.cpp)
void add_trials_commands(CLI::App& app);  // pinnpc trials                 (cmd_trials.cpp)
void add_adopt_commands(CLI::App& app);   // pinnpc adopt                  (cmd_adopt.cpp)
void add_controllers_commands(CLI::App& app);  // pinnpc controllers      (cmd_controllers.cpp)

}  // namespace pinnpc::cli
