#pragma once
// Child processes of the campaign commands (`pinnpc reproduce` runs `pinnpc sim`, `pinnpc
// identify`, `pinnpc datagen`, `pinnpc train` and the report script as children): started with
// fork + execve (no shell), stdin from /dev/null, stdout and stderr together into a log file.
// A child never outlives its campaign: it gets SIGTERM when the thread that started it ends
// (the parent-death signal, so also when the campaign is killed with SIGKILL), it is registered
// with the interrupt cleanup (common/interrupt.hpp: SIGINT/SIGTERM to the campaign stop it) and
// it starts with an empty signal mask.
#include <filesystem>
#include <string>
#include <vector>

namespace pinnpc::experiments {

struct ProcessResult {
  int exit_code = 0;       // the child's exit status; 128 + N if signal N ended it
  bool signaled = false;   // a signal ended it
  bool ok() const { return exit_code == 0 && !signaled; }
};

// Runs argv (argv[0] looked up on PATH when it has no '/') and waits for it; its stdout and
// stderr go to `log` (created or truncated). Throws std::runtime_error "cannot run PROGRAM (…)"
// if it cannot be started (e.g. not found) or `log` cannot be opened, and "interrupted" if the
// process is being interrupted (no child is started then).
ProcessResult run_process(const std::vector<std::string>& argv, const std::filesystem::path& log);

// The last non-empty line of a text file (a child's error), at most 300 characters; "" if none.
std::string last_line(const std::filesystem::path& file);

// The running executable (/proc/self/exe).
std::string self_executable();

// argv as one line a shell would run (arguments with spaces or shell characters single-quoted).
std::string command_line(const std::vector<std::string>& argv);

}  // namespace pinnpc::experiments
