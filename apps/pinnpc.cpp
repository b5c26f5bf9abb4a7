// pinnpc — command-line entry point. See `pinnpc --help` and README.md. The same main builds
// pinnpc-train (PINNPC_TRAINER_BINARY: `train` and `eval-model`, linked with libtorch), which
// pinnpc's own `train` and `eval-model` exec, so that no other command loads libtorch.
#include <cstdio>
#include <exception>

#include "apps/commands.hpp"
#include "common/error.hpp"
#include "common/file_util.hpp"
#include "common/interrupt.hpp"

namespace pinnpc::cli {
namespace {
int g_exit_code = 0;
std::vector<std::string> g_invocation;
}
void set_command(CLI::App* sub, std::function<int()> fn) {
  sub->callback([fn = std::move(fn)] { g_exit_code = fn(); });
}
int current_exit_code() { return g_exit_code; }
const std::vector<std::string>& invocation() { return g_invocation; }
}  // namespace pinnpc::cli

// Exit codes: 0 done, 2 bad input (pinnpc::InputError, a usage error), 1 a runtime failure;
// a failed command leaves no directory it created empty. SIGINT/SIGTERM/SIGHUP: the interrupt
// cleanup (common/interrupt.hpp), then death by the signal.
namespace {

// The command line run, its exit code: 0 done, 2 bad input, 1 a runtime failure.
int run(int argc, char** argv) {
  pinnpc::cli::g_invocation.assign(argv, argv + argc);
  CLI::App app{"pinnpc: OPI-PINNPC — payload identification, PINN and NMPC for quadrupeds"};
  app.require_subcommand(1);
#ifdef PINNPC_TRAINER_BINARY
  // pinnpc-train: the two commands that need libtorch (pinnpc forwards them here).
  pinnpc::cli::add_train_commands(app);
#else
  pinnpc::cli::add_qp_commands(app);
  pinnpc::cli::add_sim_commands(app);
#ifdef PINNPC_HAVE_TRAINER
  pinnpc::cli::add_train_forwarders(app);
#endif
  pinnpc::cli::add_data_commands(app);
  pinnpc::cli::add_identify_commands(app);
  pinnpc::cli::add_reproduce_commands(app);
  pinnpc::cli::add_trials_commands(app);
  pinnpc::cli::add_adopt_commands(app);
  pinnpc::cli::add_controllers_commands(app);
#endif
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help / --version: CLI11 prints them (exit 0). A usage error: one line, exit 2
    // (CLI11's own report adds a second line, "Run with --help for more information.").
    if (e.get_exit_code() == 0) return app.exit(e);
    std::fprintf(stderr, "error: %s\n", pinnpc::printable(e.what()).c_str());
    return pinnpc::kExitBadInput;
  } catch (const pinnpc::InputError& e) {
    pinnpc::remove_created_empty_dirs();
    std::fprintf(stderr, "error: %s\n", e.what());
    return pinnpc::kExitBadInput;
  } catch (const std::exception& e) {
    pinnpc::remove_created_empty_dirs();
    std::fprintf(stderr, "error: %s\n", pinnpc::printable(e.what()).c_str());
    return pinnpc::kExitRuntime;
  } catch (...) {
    pinnpc::remove_created_empty_dirs();
    std::fprintf(stderr, "error: an unknown failure\n");
    return pinnpc::kExitRuntime;
  }
  if (pinnpc::cli::g_exit_code != 0) pinnpc::remove_created_empty_dirs();
  return pinnpc::cli::g_exit_code;
}

}  // namespace

int main(int argc, char** argv) {
  pinnpc::install_interrupt_cleanup();
  const int rc = run(argc, argv);
  pinnpc::await_interrupt_cleanup();
  return rc;
}
