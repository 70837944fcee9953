// Progress of long work: a redrawn bar with count, rate and ETA on a terminal; throttled plain
// lines (every few seconds) when the output is a file or pipe. Thread-safe: any thread may call
// update()/advance().
#pragma once

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <mutex>
#include <string>

namespace voxgrasp {

class Progress {
 public:
  // total <= 0 means unknown (no ETA). `out` defaults to stderr so stdout stays machine-readable.
  Progress(std::string label, std::int64_t total, std::FILE* out = stderr);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  // Work resumed part-way: `already_done` items count as done but not towards the rate.
  void resume_from(std::int64_t already_done);
  // Sets the absolute count of finished items; `status` is shown after the rate (e.g. "loss 0.31").
  void update(std::int64_t done, const std::string& status = "");
  void advance(std::int64_t n = 1, const std::string& status = "");
  // Final line with count, time and rate, plus an optional summary.
  void finish(const std::string& summary = "");

  double elapsed_seconds() const;
  std::int64_t done() const { return done_; }
  // For tests and non-interactive use: force plain throttled lines.
  void set_interactive(bool interactive) { interactive_ = interactive; }
  void set_line_interval_seconds(double s) { line_interval_s_ = s; }

 private:
  void draw(bool force);
  std::string line() const;

  using Clock = std::chrono::steady_clock;
  std::string label_;
  std::int64_t total_;
  std::FILE* out_;
  bool interactive_;
  bool finished_ = false;
  bool drawn_ = false;
  std::int64_t done_ = 0;
  std::int64_t start_done_ = 0;  // items already done when started (resumed work)
  std::string status_;
  Clock::time_point start_;
  Clock::time_point last_draw_;
  double line_interval_s_ = 5.0;
  mutable std::mutex mutex_;
};

// "1h02m", "3m07s", "12.3s"
std::string format_duration(double seconds);

}  // namespace voxgrasp
