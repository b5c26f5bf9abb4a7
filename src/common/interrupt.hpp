#pragma once
// What SIGINT, SIGTERM and SIGHUP do to a pinnpc process: it stops its child processes,
// removes its temporary files and folders, and then ends by that signal (exit status 128 + N
// as a shell reports it), so an interrupted command leaves neither orphans nor half-written
// names behind (docs/outputs.md "Interrupts and failures").
//
// install_interrupt_cleanup() (main, first) installs a handler of the three signals (one that
// was ignored when pinnpc started, as under nohup, stays ignored) that hands the signal to a
// cleanup thread through a pipe. On one the thread: marks the process
// interrupted (interrupted() turns true; no child can be registered any more), sends SIGTERM
// to every registered child, waits up to 5 s for them to be reaped (then SIGKILL), removes every
// registered temporary path, and sends the signal again with its default action. A process that
// did not install it (a test, the Python module) keeps the default actions; the registries then
// only record. Child processes start with the default actions (execve resets handlers).
#include <filesystem>
#include <sys/types.h>

namespace pinnpc {

void install_interrupt_cleanup();
// A signal has arrived (the cleanup is under way).
bool interrupted();
// If a signal has arrived: blocks until the cleanup ends the process by it (never returns);
// otherwise returns at once. main calls it before it returns, so that an interrupted command
// ends by its signal rather than by the exit code its interrupted work came back with.
void await_interrupt_cleanup();

// Registers a child process to stop on an interrupt; false (nothing registered) if the process
// is already interrupted: the caller must then stop the child itself.
bool register_child(pid_t pid);
// After the child was reaped.
void unregister_child(pid_t pid);

// A path (file or folder) removed by the interrupt cleanup while the object lives.
class TempPathGuard {
 public:
  explicit TempPathGuard(std::filesystem::path path);
  TempPathGuard(const TempPathGuard&) = delete;
  TempPathGuard& operator=(const TempPathGuard&) = delete;
  ~TempPathGuard();

 private:
  std::filesystem::path path_;
};

}  // namespace pinnpc
