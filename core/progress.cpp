#include "core/progress.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>

namespace voxgrasp {

std::string format_duration(double s) {
  char buf[32];
  if (!std::isfinite(s) || s < 0) return "?";
  if (s < 60) {
    std::snprintf(buf, sizeof buf, "%.1fs", s);
  } else if (s < 3600) {
    std::snprintf(buf, sizeof buf, "%dm%02ds", int(s) / 60, int(s) % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%dh%02dm", int(s) / 3600, (int(s) % 3600) / 60);
  }
  return buf;
}

Progress::Progress(std::string label, std::int64_t total, std::FILE* out)
    : label_(std::move(label)),
      total_(total),
      out_(out),
      interactive_(out != nullptr && isatty(fileno(out))),
      start_(Clock::now()),
      last_draw_(start_) {}

Progress::~Progress() {
  if (!finished_ && interactive_ && out_) std::fputc('\n', out_);
}

double Progress::elapsed_seconds() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }

void Progress::resume_from(std::int64_t already_done) {
  std::lock_guard<std::mutex> lock(mutex_);
  done_ = already_done;
  start_done_ = already_done;
}

void Progress::update(std::int64_t done, const std::string& status) {
  std::lock_guard<std::mutex> lock(mutex_);
  done_ = done;
  if (!status.empty()) status_ = status;
  draw(false);
}

void Progress::advance(std::int64_t n, const std::string& status) {
  std::lock_guard<std::mutex> lock(mutex_);
  done_ += n;
  if (!status.empty()) status_ = status;
  draw(false);
}

std::string Progress::line() const {
  double t = std::chrono::duration<double>(Clock::now() - start_).count();
  double rate = t > 0 ? double(done_ - start_done_) / t : 0.0;
  char buf[256];
  std::string s = label_;
  if (total_ > 0) {
    double frac = std::clamp(double(done_) / double(total_), 0.0, 1.0);
    if (interactive_) {
      const int width = 24;
      int filled = int(frac * width);
      s += " [";
      s += std::string(filled, '#');
      s += std::string(width - filled, '.');
      s += "]";
    }
    std::snprintf(buf, sizeof buf, " %lld/%lld (%.0f%%)", (long long)done_, (long long)total_, 100.0 * frac);
    s += buf;
  } else {
    std::snprintf(buf, sizeof buf, " %lld", (long long)done_);
    s += buf;
  }
  std::snprintf(buf, sizeof buf, " %.3g/s", rate);
  s += buf;
  if (total_ > 0 && rate > 0 && done_ < total_) {
    s += " ETA " + format_duration(double(total_ - done_) / rate);
  }
  s += " elapsed " + format_duration(t);
  if (!status_.empty()) s += "  " + status_;
  return s;
}

void Progress::draw(bool force) {
  if (!out_ || finished_) return;
  auto now = Clock::now();
  double since = std::chrono::duration<double>(now - last_draw_).count();
  double min_interval = interactive_ ? 0.1 : line_interval_s_;
  if (!force && drawn_ && since < min_interval) return;
  drawn_ = true;
  last_draw_ = now;
  std::string l = line();
  if (interactive_) {
    std::fprintf(out_, "\r%s\033[K", l.c_str());
  } else {
    std::fprintf(out_, "%s\n", l.c_str());
  }
  std::fflush(out_);
}

void Progress::finish(const std::string& summary) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (finished_ || !out_) return;
  if (!summary.empty()) status_ = summary;
  draw(true);
  if (interactive_) std::fputc('\n', out_);
  std::fflush(out_);
  finished_ = true;
}

}  // namespace voxgrasp
