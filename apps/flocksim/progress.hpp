// The progress line of the CLI's long commands (run, mc, sweep, compare): work
// done of total, its rate and the time left, redrawn in place on stderr with \r.
// One component so that every command looks the same (docs/architecture.md,
// "Progress"). It stays silent when stderr is not a terminal (a log, a pipe, a
// test), with --quiet, and for work that is over within the first two seconds.
#pragma once

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <string>

#include <fmt/format.h>

namespace flocksim::cli {

class Progress {
 public:
  /// `label` leads the line ("run argos-flocking-10000"), `unit` names the work ("steps", "runs").
  /// `enabled` false (--quiet) draws nothing; neither does a stderr that is not a terminal.
  Progress(std::string label, long long total, std::string unit, bool enabled)
      : label_(std::move(label)), unit_(std::move(unit)), total_(total),
        enabled_(enabled && isatty(STDERR_FILENO) != 0), quiet_seconds_(quiet_period()), start_(Clock::now()) {}
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;
  ~Progress() { finish(); }

  /// `done` of the total are finished; safe from any thread, redraws at most 4 times a second.
  void update(long long done) {
    if (!enabled_) return;
    std::lock_guard lock(mutex_);
    done_ = done;
    const double elapsed = seconds();
    if (elapsed < quiet_seconds_ || (drawn_ && elapsed - last_draw_ < 0.25 && done < total_)) return;
    draw(elapsed);
  }

  /// A line of its own above the progress line (sweep's finished cells): printed whether or not the line is drawn.
  void note(const std::string& line) {
    std::lock_guard lock(mutex_);
    if (drawn_) std::fputs("\r\033[K", stderr);
    std::fputs((line + "\n").c_str(), stderr);
    if (drawn_) draw(seconds());
  }

  /// Erases the line, so that what follows on the terminal starts clean (idempotent).
  void finish() {
    std::lock_guard lock(mutex_);
    if (drawn_) std::fputs("\r\033[K", stderr);
    drawn_ = false;
    enabled_ = false;
  }

 private:
  using Clock = std::chrono::steady_clock;

  // 2 s; env FLOCKSIM_PROGRESS_AFTER (seconds) overrides it, so that a test can
  // see the line without a run that lasts.
  static double quiet_period() {
    const char* env = std::getenv("FLOCKSIM_PROGRESS_AFTER");
    if (env == nullptr || *env == '\0') return 2.0;
    char* end = nullptr;
    const double v = std::strtod(env, &end);
    return end != env && v >= 0.0 ? v : 2.0;
  }

  double seconds() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }

  static std::string clock_text(double s) {
    const long long t = static_cast<long long>(s + 0.5);
    return t >= 3600 ? fmt::format("{}:{:02}:{:02}", t / 3600, t / 60 % 60, t % 60) : fmt::format("{}:{:02}", t / 60, t % 60);
  }

  void draw(double elapsed) {
    const double rate = elapsed > 0.0 ? static_cast<double>(done_) / elapsed : 0.0;
    std::string line = fmt::format("{}: {}/{} {}", label_, done_, total_, unit_);
    if (total_ > 0) line += fmt::format(" ({:.0f}%)", 100.0 * static_cast<double>(done_) / static_cast<double>(total_));
    line += rate >= 10.0 ? fmt::format("  {:.0f} {}/s", rate, unit_) : fmt::format("  {:.2g} {}/s", rate, unit_);
    line += fmt::format("  elapsed {}", clock_text(elapsed));
    if (rate > 0.0 && done_ < total_) line += fmt::format("  ETA {}", clock_text(static_cast<double>(total_ - done_) / rate));
    std::fputs(("\r\033[K" + line).c_str(), stderr);
    std::fflush(stderr);
    drawn_ = true;
    last_draw_ = elapsed;
  }

  std::string label_, unit_;
  long long total_ = 0, done_ = 0;
  bool enabled_ = false, drawn_ = false;
  double quiet_seconds_ = 2.0;
  double last_draw_ = 0.0;
  Clock::time_point start_;
  std::mutex mutex_;
};

}  // namespace flocksim::cli
