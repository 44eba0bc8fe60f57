#include "hairfab/util/progress.h"

#include <unistd.h>

#include <cstdio>

namespace hairfab {
namespace {
std::atomic<int> g_enabled{-1};  // -1: decide by isatty
}

void Progress::set_enabled(bool enabled) { g_enabled = enabled ? 1 : 0; }

Progress::Progress(std::string label, std::uint64_t total)
    : label_(std::move(label)), total_(total), start_(std::chrono::steady_clock::now()) {
  int e = g_enabled;
  active_ = e == 1 || (e == -1 && isatty(fileno(stderr)));
}

Progress::~Progress() { finish(); }

void Progress::advance(std::uint64_t n) {
  std::uint64_t done = done_.fetch_add(n) + n;
  if (!active_) return;
  auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(
                std::chrono::steady_clock::now() - start_)
                .count();
  std::int64_t last = last_draw_ms_;
  // Redraw at most 10 times a second.
  if (ms - last >= 100 && last_draw_ms_.compare_exchange_strong(last, ms)) draw(done);
}

void Progress::draw(std::uint64_t done) {
  const int kWidth = 30;
  double frac = total_ ? static_cast<double>(done) / static_cast<double>(total_) : 1.0;
  if (frac > 1) frac = 1;
  int filled = static_cast<int>(frac * kWidth);
  std::string bar(filled, '#');
  bar.resize(kWidth, '.');
  std::fprintf(stderr, "\r%s [%s] %3d%%", label_.c_str(), bar.c_str(),
               static_cast<int>(frac * 100));
  std::fflush(stderr);
}

void Progress::finish() {
  if (finished_) return;
  finished_ = true;
  if (!active_) return;
  draw(total_);
  std::fprintf(stderr, "\n");
}

}  // namespace hairfab
