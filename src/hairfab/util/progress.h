// A progress bar on stderr for long work, drawn only when stderr is a
// terminal (so logs and CI output stay clean). Thread-safe advance().
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <string>

namespace hairfab {

class Progress {
 public:
  // total: number of work items; label: shown before the bar.
  Progress(std::string label, std::uint64_t total);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  void advance(std::uint64_t n = 1);
  void finish();

  // Globally disable bars (the CLI's --quiet) or force them (tests).
  static void set_enabled(bool enabled);

 private:
  void draw(std::uint64_t done);
  std::string label_;
  std::uint64_t total_;
  std::atomic<std::uint64_t> done_{0};
  std::atomic<std::int64_t> last_draw_ms_{-1000};
  std::chrono::steady_clock::time_point start_;
  bool active_;
  bool finished_ = false;
};

}  // namespace hairfab
