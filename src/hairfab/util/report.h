// The one report every pipeline fills (DESIGN.md "every pipeline fills the
// shared Report"): stage timings in the order the stages ran, counters,
// quality metrics and structured events. An event is a stable code plus
// typed fields (COLMAP's status enums are the model), never prose: tests and
// callers branch on `code`, the CLI and docs print `describe(event)`.
//
// Pipelines embed a Report in their own typed report (PrintableReport holds
// the printability check and the fidelity metrics besides); util/json.h
// writes both to JSON through their field lists.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "hairfab/util/fields.h"
#include "hairfab/util/timer.h"

namespace hairfab {

using ReportValue = std::variant<bool, std::int64_t, double, std::string>;

struct ReportField {
  std::string name;
  ReportValue value;
};

struct ReportEvent {
  // Dotted, stable identifier: "<stage>.<what>" ("rewrap.applied",
  // "remesh.fallback"). Codes are listed in the pipeline's header.
  std::string code;
  std::vector<ReportField> fields;

  // The field's value, or null when the event has no such field.
  const ReportValue* field(std::string_view name) const;
  // A numeric field as double (bool and integers convert); NaN when absent
  // or a string.
  double number(std::string_view name) const;
};

// "rewrap.applied (offset_mm=0.84, reason=self_intersections)".
std::string describe(const ReportEvent& event);

struct StageTime {
  std::string name;
  double seconds = 0;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("name", s.name);
    v("seconds", s.seconds, {.unit = "s"});
  }
};

struct Report {
  std::vector<StageTime> stages;  // in the order they ran; a stage may repeat
  std::vector<std::pair<std::string, std::int64_t>> counters;
  std::vector<std::pair<std::string, double>> metrics;
  std::vector<ReportEvent> events;

  void add_stage(std::string name, double seconds);
  // Sum of the seconds of every stage with this name (0 when none ran).
  double stage_seconds(std::string_view name) const;
  double total_stage_seconds() const;

  void set_counter(std::string_view name, std::int64_t value);
  void add_counter(std::string_view name, std::int64_t delta);
  std::int64_t counter(std::string_view name) const;  // 0 when unset

  void set_metric(std::string_view name, double value);
  double metric(std::string_view name) const;  // NaN when unset

  ReportEvent& add_event(std::string code, std::vector<ReportField> fields = {});
  bool has_event(std::string_view code) const;
  std::size_t count_events(std::string_view code) const;
  // The first event with this code, or null.
  const ReportEvent* find_event(std::string_view code) const;

  // Declares the stages, counters, metrics and events as fields of a
  // pipeline's own report (its fields() calls this on its Report), so they
  // appear at the top level of its JSON.
  template <class R, class V>
  static void run_fields(R& run, V& v) {
    v("stages", run.stages);
    v("counters", run.counters);
    v("metrics", run.metrics);
    v("events", run.events);
  }
};

// Times a scope into report->stages (when not null) and logs the stage's
// time on destruction (the CLI's progress lines on stderr).
class ScopedStage {
 public:
  ScopedStage(Report* report, std::string name);
  ~ScopedStage();
  ScopedStage(const ScopedStage&) = delete;
  ScopedStage& operator=(const ScopedStage&) = delete;

 private:
  Report* report_;
  std::string name_;
  Timer timer_;
};

}  // namespace hairfab
