#include "experiments/campaigns/process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include "common/interrupt.hpp"

extern char** environ;

namespace pinnpc::experiments {

namespace fs = std::filesystem;

namespace {

// The file execve runs for argv[0]: itself if it names a path, else the first executable on PATH.
std::string resolve_program(const std::string& program) {
  if (program.find('/') != std::string::npos) return program;
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "/usr/local/bin:/usr/bin:/bin";
  for (std::size_t begin = 0; begin <= dirs.size();) {
    const std::size_t end = std::min(dirs.find(':', begin), dirs.size());
    const std::string dir = end > begin ? dirs.substr(begin, end - begin) : ".";
    const std::string file = dir + "/" + program;
    if (access(file.c_str(), X_OK) == 0 && !fs::is_directory(file)) return file;
    begin = end + 1;
  }
  throw std::runtime_error("cannot run " + program + " (not found)");
}

// The child between fork and execve: only async-signal-safe calls. Reports a failure's errno
// through `report` (close-on-exec: the parent reads nothing when execve succeeds).
[[noreturn]] void exec_child(const char* program, char* const* args, const char* log, int report, pid_t parent) {
  sigset_t none;
  sigemptyset(&none);
  sigprocmask(SIG_SETMASK, &none, nullptr);
  prctl(PR_SET_PDEATHSIG, SIGTERM);
  if (getppid() != parent) _exit(127);  // the parent ended before prctl
  const int in = open("/dev/null", O_RDONLY);
  const int out = open(log, O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (in >= 0 && out >= 0 && dup2(in, 0) >= 0 && dup2(out, 1) >= 0 && dup2(out, 2) >= 0) execve(program, args, environ);
  const int err = errno;
  while (write(report, &err, sizeof err) < 0 && errno == EINTR) {
  }
  _exit(127);
}

}  // namespace

ProcessResult run_process(const std::vector<std::string>& argv, const fs::path& log) {
  if (argv.empty()) throw std::runtime_error("cannot run a process without a program");
  if (interrupted()) throw std::runtime_error("interrupted");
  const std::string program = resolve_program(argv[0]);
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  int report[2];
  if (pipe2(report, O_CLOEXEC) != 0) throw std::runtime_error("cannot run " + argv[0] + " (" + std::strerror(errno) + ")");
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid == 0) exec_child(program.c_str(), args.data(), log.c_str(), report[1], parent);
  close(report[1]);
  if (pid < 0) {
    close(report[0]);
    throw std::runtime_error("cannot run " + argv[0] + " (" + std::strerror(errno) + ")");
  }
  const bool registered = register_child(pid);
  if (!registered) kill(pid, SIGTERM);
  int err = 0;
  ssize_t got;
  while ((got = read(report[0], &err, sizeof err)) < 0 && errno == EINTR) {
  }
  close(report[0]);
  // Wait without reaping, unregister, then reap: the pid cannot be reused while registered.
  siginfo_t info{};
  while (waitid(P_PID, static_cast<id_t>(pid), &info, WEXITED | WNOWAIT) < 0 && errno == EINTR) {
  }
  unregister_child(pid);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw std::runtime_error("waiting for " + argv[0] + ": " + std::strerror(errno));
  }
  if (got == static_cast<ssize_t>(sizeof err))
    throw std::runtime_error("cannot run " + argv[0] + " (" + (err == ENOENT ? "not found" : std::strerror(err)) + ")");
  if (!registered) throw std::runtime_error("interrupted");
  ProcessResult r;
  if (WIFSIGNALED(status)) {
    r.signaled = true;
    r.exit_code = 128 + WTERMSIG(status);
  } else {
    r.exit_code = WEXITSTATUS(status);
  }
  return r;
}

std::string last_line(const fs::path& file) {
  std::ifstream in(file);
  std::string line, last;
  while (std::getline(in, line)) {
    const auto end = line.find_last_not_of(" \t\r");
    if (end == std::string::npos) continue;
    // a progress bar redraws one line with \r: keep what was drawn last
    const auto cr = line.rfind('\r', end);
    last = line.substr(cr == std::string::npos ? 0 : cr + 1, end + 1 - (cr == std::string::npos ? 0 : cr + 1));
  }
  return last.size() > 300 ? last.substr(0, 300) + "…" : last;
}

std::string self_executable() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("cannot find the running executable (/proc/self/exe): " + ec.message());
  return p.string();
}

std::string command_line(const std::vector<std::string>& argv) {
  std::string out;
  for (const std::string& a : argv) {
    const bool plain = !a.empty() && a.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                                         "0123456789_+-=./:,@%") == std::string::npos;
    std::string quoted = "'";
    for (char ch : a) quoted += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
    out += (out.empty() ? "" : " ") + (plain ? a : quoted + "'");
  }
  return out;
}

}  // namespace pinnpc::experiments
