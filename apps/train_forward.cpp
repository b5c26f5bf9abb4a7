// `pinnpc train` and `pinnpc eval-model` in the torch-free pinnpc binary: each replaces the
// process (execv) by pinnpc-train, the binary beside it that links libtorch, with the same
// arguments. Loading libtorch costs about a second of static initialization per process
// (measured on the 2-core VM: 0.96 s for an empty program linked with libtorch_cpu), which
// every other command — and every child run of a campaign — would pay if pinnpc linked it.
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "apps/commands.hpp"
#include "common/error.hpp"

namespace pinnpc::cli {
namespace {

namespace fs = std::filesystem;

// pinnpc-train beside the running executable.
std::string trainer_binary() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("cannot find the running executable (/proc/self/exe): " + ec.message());
  return (self.parent_path() / "pinnpc-train").string();
}

[[noreturn]] void exec_trainer() {
  const std::string binary = trainer_binary();
  // argv[0] stays the one pinnpc was started with: the trainer's usage lines and the command
  // line it records read as this invocation's.
  std::vector<std::string> args = invocation();
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  ::execv(binary.c_str(), argv.data());
  throw std::runtime_error("cannot run the trainer " + binary + ": " + std::strerror(errno) +
                           " (pinnpc was built without PINNPC_BUILD_TRAINER, or the file was moved)");
}

void add_forwarder(CLI::App& app, const std::string& name, const std::string& description) {
  auto* sub = app.add_subcommand(name, description);
  sub->prefix_command();     // every argument after the command goes to the trainer as it is
  sub->set_help_flag();      // --help too: the trainer prints the command's help
  sub->allow_extras();
  set_command(sub, [] { exec_trainer(); return 0; });
}

}  // namespace

void add_train_forwarders(CLI::App& app) {
  add_forwarder(app, "train", "Train the PINN (and its data-only baseline) on a dataset");
  add_forwarder(app, "eval-model", "One-step and open-loop rollout errors of the PINN, the data-only network and the SRB model");
}

}  // namespace pinnpc::cli
