#include "common/interrupt.hpp"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <mutex>
#include <set>
#include <thread>
#include <vector>

namespace pinnpc {

namespace {

std::atomic<bool> g_interrupted{false};
std::atomic<bool> g_signal_received{false};  // set by the handler itself (lock-free: async-signal-safe)

struct Registry {
  std::mutex mutex;
  std::set<pid_t> children;
  std::vector<std::filesystem::path> temps;  // a multiset: two guards of one path both count
};

Registry& registry() {
  static Registry r;
  return r;
}

constexpr int kSignals[] = {SIGINT, SIGTERM, SIGHUP};
int g_pipe[2] = {-1, -1};  // the handler writes the signal's number, the cleanup thread reads it

// The handler (any thread may run it): only hands the signal to the cleanup thread.
void on_signal(int sig) {
  const int saved = errno;
  g_signal_received.store(true);
  const unsigned char b = static_cast<unsigned char>(sig);
  while (write(g_pipe[1], &b, 1) < 0 && errno == EINTR) {
  }
  errno = saved;
}

void signal_children(int sig) {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  for (const pid_t pid : r.children) kill(pid, sig);
}

bool children_left() {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  return !r.children.empty();
}

// The cleanup thread: waits for a signal, cleans up, dies of it.
void cleanup_on_signal() {
  unsigned char b = 0;
  while (read(g_pipe[0], &b, 1) != 1) {
  }
  const int sig = b;
  {
    Registry& r = registry();
    std::lock_guard<std::mutex> lock(r.mutex);  // no child is registered from now on
    g_interrupted = true;
  }
  signal_children(SIGTERM);
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (children_left() && std::chrono::steady_clock::now() < give_up)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  if (children_left()) {
    signal_children(SIGKILL);
    const auto last = std::chrono::steady_clock::now() + std::chrono::seconds(1);
    while (children_left() && std::chrono::steady_clock::now() < last)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  {
    Registry& r = registry();
    std::lock_guard<std::mutex> lock(r.mutex);
    std::error_code ec;
    for (const auto& p : r.temps) std::filesystem::remove_all(p, ec);
  }
  signal(sig, SIG_DFL);
  kill(getpid(), sig);  // the default action: the process ends by the signal
}

}  // namespace

void install_interrupt_cleanup() {
  if (g_pipe[0] >= 0 || pipe2(g_pipe, O_CLOEXEC) != 0) return;
  std::thread(cleanup_on_signal).detach();
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sa.sa_flags = SA_RESTART;
  sigemptyset(&sa.sa_mask);
  for (const int sig : kSignals) {
    struct sigaction old {};
    sigaction(sig, nullptr, &old);
    if (old.sa_handler == SIG_IGN) continue;  // ignored by the parent (nohup, a background job): stays so
    sigaction(sig, &sa, nullptr);
  }
}

bool interrupted() { return g_interrupted; }

void await_interrupt_cleanup() {
  if (!g_signal_received.load()) return;
  for (;;) pause();  // the cleanup thread ends the process by the signal
}

bool register_child(pid_t pid) {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  if (g_interrupted) return false;
  r.children.insert(pid);
  return true;
}

void unregister_child(pid_t pid) {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  r.children.erase(pid);
}

TempPathGuard::TempPathGuard(std::filesystem::path path) : path_(std::move(path)) {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  r.temps.push_back(path_);
}

TempPathGuard::~TempPathGuard() {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  const auto it = std::find(r.temps.begin(), r.temps.end(), path_);
  if (it != r.temps.end()) r.temps.erase(it);
}

}  // namespace pinnpc
