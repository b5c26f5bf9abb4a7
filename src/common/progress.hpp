#pragma once
// A progress indicator for long CLI jobs (dataset generation, sweeps), on stderr by default.
// On a terminal it redraws one line in place,
//   "datagen [##########----------]  50.0% 50/100 instances  elapsed 1m05s  ETA 1m05s";
// otherwise (a log file, CI) it prints that line without the bar, at most every
// plain_interval_s seconds and once at the end, so logs stay short.
// Thread-safe: update() and finish() may be called from any thread.
#include <chrono>
#include <cstdio>
#include <mutex>
#include <string>

namespace pinnpc {

struct ProgressSettings {
  std::string label = "progress";  // first word of the line
  std::string unit = "items";      // what is counted, after "done/total"
  int bar_width = 30;              // characters of the bar (terminal mode), ≥ 1
  double redraw_interval_s = 0.2;  // s, least time between two terminal redraws, ≥ 0
  double plain_interval_s = 10.0;  // s, least time between two lines off a terminal, ≥ 0
  // Throws InputError("", "progress.<field>", "expected …, got …").
  void validate() const;
};

// "42s", "3m07s", "1h02m" (s ≥ 0, rounded to the second); "--" for a negative or
// non-finite value (an ETA that is not known yet).
std::string format_duration(double seconds);

// The progress line for `done` of `total` units after `elapsed_s` seconds, with a bar if
// `bar`. The ETA extrapolates the mean rate so far: elapsed · (total − done) / done ("--"
// while done = 0). `done` may be fractional (partly finished units).
std::string format_progress(const ProgressSettings& settings, double done, double total, double elapsed_s, bool bar);

class Progress {
 public:
  // Starts the clock. `out` is the stream written to; terminal mode if it is a TTY.
  // Validates the settings (throws InputError). total ≥ 0.
  Progress(const ProgressSettings& settings, double total, std::FILE* out = stderr);
  // Same, with the mode forced (tests, --no-progress style options).
  Progress(const ProgressSettings& settings, double total, std::FILE* out, bool terminal);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  // Reports `done` units (clamped to [0, total]); prints if the mode's interval has passed.
  void update(double done);
  // Prints the final line, with done = total (finish()) or the given count (a job that
  // stopped early), and ends it with a newline. Only the first call prints.
  void finish();
  void finish(double done);

  bool terminal() const { return terminal_; }
  double elapsed_s() const;

 private:
  void print_locked(double done, bool final);

  ProgressSettings settings_;
  double total_;
  std::FILE* out_;
  bool terminal_;
  std::chrono::steady_clock::time_point start_, last_print_;
  bool printed_ = false, finished_ = false;
  double done_ = 0.0;
  std::mutex mutex_;
};

}  // namespace pinnpc
