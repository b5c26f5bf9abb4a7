#include "common/progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>

#include "common/error.hpp"

namespace pinnpc {

void ProgressSettings::validate() const {
  if (bar_width < 1)
    throw InputError("", "progress.bar_width", "expected a width >= 1, got " + std::to_string(bar_width));
  if (!(redraw_interval_s >= 0.0 && std::isfinite(redraw_interval_s)))
    throw InputError("", "progress.redraw_interval_s", "expected an interval >= 0 s, got " + std::to_string(redraw_interval_s));
  if (!(plain_interval_s >= 0.0 && std::isfinite(plain_interval_s)))
    throw InputError("", "progress.plain_interval_s", "expected an interval >= 0 s, got " + std::to_string(plain_interval_s));
}

std::string format_duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0.0) return "--";
  const long s = std::lround(seconds);
  char b[32];
  if (s < 60)
    std::snprintf(b, sizeof b, "%lds", s);
  else if (s < 3600)
    std::snprintf(b, sizeof b, "%ldm%02lds", s / 60, s % 60);
  else
    std::snprintf(b, sizeof b, "%ldh%02ldm", s / 3600, (s % 3600) / 60);
  return b;
}

std::string format_progress(const ProgressSettings& settings, double done, double total, double elapsed_s, bool bar) {
  const double fraction = total > 0.0 ? std::clamp(done / total, 0.0, 1.0) : 1.0;
  std::string line = settings.label;
  if (bar) {
    const auto filled = static_cast<int>(std::floor(fraction * settings.bar_width));
    line += " [" + std::string(static_cast<std::size_t>(filled), '#') +
            std::string(static_cast<std::size_t>(settings.bar_width - filled), '-') + "]";
  }
  char b[160];
  std::snprintf(b, sizeof b, " %5.1f%% %ld/%ld %s  elapsed %s  ETA %s", 100.0 * fraction, std::lround(std::floor(done)),
                std::lround(total), settings.unit.c_str(), format_duration(elapsed_s).c_str(),
                format_duration(done > 0.0 ? elapsed_s * (total - done) / done : -1.0).c_str());
  return line + b;
}

Progress::Progress(const ProgressSettings& settings, double total, std::FILE* out)
    : Progress(settings, total, out, ::isatty(::fileno(out)) == 1) {}

Progress::Progress(const ProgressSettings& settings, double total, std::FILE* out, bool terminal)
    : settings_(settings), total_(std::max(0.0, total)), out_(out), terminal_(terminal) {
  settings_.validate();
  start_ = last_print_ = std::chrono::steady_clock::now();
}

Progress::~Progress() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (terminal_ && printed_ && !finished_) std::fputc('\n', out_);
}

double Progress::elapsed_s() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void Progress::update(double done) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (finished_) return;
  done_ = std::clamp(done, 0.0, total_);
  const double since = std::chrono::duration<double>(std::chrono::steady_clock::now() - last_print_).count();
  const double interval = terminal_ ? settings_.redraw_interval_s : settings_.plain_interval_s;
  if (since >= interval) print_locked(done_, false);
}

void Progress::finish() { finish(total_); }

void Progress::finish(double done) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (finished_) return;
  print_locked(std::clamp(done, 0.0, total_), true);
  finished_ = true;
}

void Progress::print_locked(double done, bool final) {
  const std::string line = format_progress(settings_, done, total_, elapsed_s(), terminal_);
  if (terminal_) {
    // \r and clear-to-end-of-line redraw the line in place.
    std::fprintf(out_, "\r%s\033[K%s", line.c_str(), final ? "\n" : "");
  } else {
    std::fprintf(out_, "%s\n", line.c_str());
  }
  std::fflush(out_);
  printed_ = true;
  last_print_ = std::chrono::steady_clock::now();
}

}  // namespace pinnpc
