#include "sim/video_encoder.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "common/error.hpp"
#include "common/file_util.hpp"
#include "common/text.hpp"

extern char** environ;

namespace pinnpc::sim {

namespace fs = std::filesystem;

namespace {

// Creates the missing directories up to `dir`; returns those it created, deepest first.
std::vector<fs::path> create_missing_dirs(const fs::path& dir) {
  std::vector<fs::path> created;
  if (dir.empty()) return created;
  std::error_code ec;
  for (fs::path p = dir; !p.empty() && !fs::exists(p, ec); p = p.parent_path()) {
    created.push_back(p);
    if (p == p.parent_path()) break;
  }
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error("video: " + dir.string() + ": cannot create directory: " + ec.message());
  return created;
}

void remove_dirs(const std::vector<fs::path>& dirs) noexcept {
  for (const fs::path& d : dirs) {
    std::error_code ec;
    fs::remove(d, ec);  // only removes an empty directory
  }
}

// Blocks SIGPIPE in the calling thread while alive, so that writing to a pipe whose reader
// exited fails with EPIPE instead of killing the process; a SIGPIPE raised meanwhile is
// consumed before the old mask is restored.
class SigpipeBlock {
 public:
  SigpipeBlock() {
    sigemptyset(&pipe_);
    sigaddset(&pipe_, SIGPIPE);
    pthread_sigmask(SIG_BLOCK, &pipe_, &old_);
  }
  ~SigpipeBlock() {
    if (!sigismember(&old_, SIGPIPE)) {
      sigset_t pending;
      sigpending(&pending);
      if (sigismember(&pending, SIGPIPE)) {
        const timespec zero{0, 0};
        sigtimedwait(&pipe_, nullptr, &zero);
      }
    }
    pthread_sigmask(SIG_SETMASK, &old_, nullptr);
  }
  SigpipeBlock(const SigpipeBlock&) = delete;
  SigpipeBlock& operator=(const SigpipeBlock&) = delete;

 private:
  sigset_t pipe_, old_;
};

}  // namespace

void EncoderSettings::validate() const {
  require_setting(width >= 16 && width <= 4096 && width % 2 == 0, "", "video.width", "an even width in [16, 4096] px",
                  width);
  require_setting(height >= 16 && height <= 4096 && height % 2 == 0, "", "video.height",
                  "an even height in [16, 4096] px", height);
  require_setting(std::isfinite(fps) && fps > 0.0 && fps <= 1000.0, "", "video.fps", "a rate in (0, 1000] Hz", fps);
  require_setting(crf >= 0 && crf <= 51, "", "video.crf", "an x264 CRF in [0, 51]", crf);
}

VideoEncoder::VideoEncoder(const fs::path& path, const EncoderSettings& settings)
    : path_(path), tmp_(temp_sibling(path)), settings_(settings) {
  settings_.validate();
  const std::vector<fs::path> created = create_missing_dirs(path_.parent_path());
  try {
    start();
  } catch (...) {
    abandon();
    remove_dirs(created);
    throw;
  }
}

VideoEncoder::~VideoEncoder() { abandon(); }

void VideoEncoder::start() {
  std::FILE* log = std::tmpfile();
  if (!log) throw std::runtime_error(std::string("video: cannot create ffmpeg's log file: ") + std::strerror(errno));
  err_fd_ = fcntl(fileno(log), F_DUPFD_CLOEXEC, 0);
  std::fclose(log);  // the anonymous file lives on through err_fd_
  int fds[2];
  if (err_fd_ < 0 || pipe2(fds, O_CLOEXEC) != 0)
    throw std::runtime_error(std::string("video: cannot create a pipe to ffmpeg: ") + std::strerror(errno));

  const std::string size = std::to_string(settings_.width) + "x" + std::to_string(settings_.height);
  std::vector<std::string> args = {"ffmpeg", "-hide_banner", "-loglevel", "error", "-nostats", "-y",
                                   "-f", "rawvideo", "-pix_fmt", "rgb24", "-s", size, "-r", format_general(settings_.fps, 6),
                                   "-i", "-", "-an", "-c:v", "libx264", "-pix_fmt", "yuv420p",
                                   "-preset", "veryfast", "-crf", std::to_string(settings_.crf),
                                   "-movflags", "+faststart", "-f", "mp4", tmp_.string()};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[0], STDIN_FILENO);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, err_fd_, STDERR_FILENO);
  // ffmpeg starts with no signal blocked (pinnpc blocks SIGINT/SIGTERM for its interrupt
  // cleanup, common/interrupt.hpp; an exec'd program would inherit the mask).
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t none;
  sigemptyset(&none);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK);
  const int rc = posix_spawnp(&child_, "ffmpeg", &actions, &attr, argv.data(), environ);
  posix_spawnattr_destroy(&attr);
  posix_spawn_file_actions_destroy(&actions);
  close(fds[0]);
  if (rc == 0 && !register_child(child_)) kill(child_, SIGTERM);  // an interrupt under way
  if (rc != 0) {
    child_ = -1;
    close(fds[1]);
    throw std::runtime_error(std::string("video: cannot run ffmpeg (") +
                             (rc == ENOENT ? "not found on PATH; scripts/install-deps.sh installs it"
                                           : std::strerror(rc)) +
                             ")");
  }
  in_fd_ = fds[1];
}

void VideoEncoder::write(const unsigned char* rgb) {
  if (in_fd_ < 0) throw std::runtime_error("video: " + path_.string() + ": the encoder is closed");
  const SigpipeBlock block;
  std::size_t left = static_cast<std::size_t>(settings_.width) * static_cast<std::size_t>(settings_.height) * 3;
  while (left > 0) {
    const ssize_t n = ::write(in_fd_, rgb, left);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int err = errno;
      close(in_fd_);
      in_fd_ = -1;
      const int status = wait_child();
      std::string why = err == EPIPE ? ffmpeg_error() : std::strerror(err);
      if (why.empty()) why = "exit status " + std::to_string(status);
      throw std::runtime_error("video: ffmpeg stopped (" + why + ")");
    }
    rgb += n;
    left -= static_cast<std::size_t>(n);
  }
  ++frames_;
}

void VideoEncoder::finish() {
  if (finished_) return;
  if (in_fd_ >= 0) close(in_fd_);
  in_fd_ = -1;
  const int status = child_ > 0 ? wait_child() : -1;
  std::error_code ec;
  if (status != 0) {
    fs::remove(tmp_, ec);
    const std::string why = ffmpeg_error();
    throw std::runtime_error("video: ffmpeg failed (exit status " + std::to_string(status) +
                             (why.empty() ? "" : ": " + why) + ")");
  }
  if (frames_ == 0) {
    fs::remove(tmp_, ec);
    throw std::runtime_error("video: " + path_.string() + ": no frame was recorded");
  }
  fs::rename(tmp_, path_, ec);
  if (ec) {
    fs::remove(tmp_, ec);
    throw std::runtime_error("video: " + path_.string() + ": cannot write: " + ec.message());
  }
  finished_ = true;
}

int VideoEncoder::wait_child() {
  siginfo_t info{};  // wait without reaping, unregister, then reap (the pid stays ours till then)
  while (waitid(P_PID, static_cast<id_t>(child_), &info, WEXITED | WNOWAIT) < 0 && errno == EINTR) {
  }
  unregister_child(child_);
  int status = 0;
  pid_t r;
  do {
    r = waitpid(child_, &status, 0);
  } while (r < 0 && errno == EINTR);
  child_ = -1;
  if (r < 0) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string VideoEncoder::ffmpeg_error() const {
  if (err_fd_ < 0) return "";
  char buf[4096];
  const off_t size = lseek(err_fd_, 0, SEEK_END);
  const off_t from = size > static_cast<off_t>(sizeof buf) ? size - static_cast<off_t>(sizeof buf) : 0;
  const ssize_t n = pread(err_fd_, buf, sizeof buf, from);
  if (n <= 0) return "";
  std::string text(buf, static_cast<std::size_t>(n));
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r' || text.back() == ' ')) text.pop_back();
  const std::size_t nl = text.find_last_of('\n');
  return printable(nl == std::string::npos ? text : text.substr(nl + 1));
}

void VideoEncoder::abandon() noexcept {
  if (in_fd_ >= 0) close(in_fd_);
  in_fd_ = -1;
  if (child_ > 0) wait_child();
  if (!finished_) {
    std::error_code ec;
    fs::remove(tmp_, ec);
  }
  if (err_fd_ >= 0) close(err_fd_);
  err_fd_ = -1;
}

}  // namespace pinnpc::sim
