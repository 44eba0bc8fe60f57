// Wall-clock time per pipeline stage, in the order the stages ran (for the
// pipeline's report: DESIGN.md "every pipeline fills a Report").
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "hairfab/util/log.h"
#include "hairfab/util/timer.h"

namespace hairfab {

using StageTimes = std::vector<std::pair<std::string, double>>;  // (stage, seconds)

// Appends (name, elapsed seconds) to `times` (when not null) on destruction
// and logs the stage's time (the CLI's progress lines on stderr).
class ScopedStage {
 public:
  ScopedStage(StageTimes* times, std::string name) : times_(times), name_(std::move(name)) {}
  ~ScopedStage() {
    log_info("  ", name_, ": ", timer_.seconds(), " s");
    if (times_) times_->emplace_back(std::move(name_), timer_.seconds());
  }
  ScopedStage(const ScopedStage&) = delete;
  ScopedStage& operator=(const ScopedStage&) = delete;

 private:
  StageTimes* times_;
  std::string name_;
  Timer timer_;
};

}  // namespace hairfab
