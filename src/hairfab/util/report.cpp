#include "hairfab/util/report.h"

#include <cmath>
#include <limits>

#include "hairfab/util/log.h"
#include "hairfab/util/options.h"

namespace hairfab {

namespace {

std::string value_text(const ReportValue& value) {
  return std::visit(
      [](const auto& v) -> std::string {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, std::string>) return v;
        else if constexpr (std::is_same_v<T, bool>) return v ? "true" : "false";
        else return detail::format_number(static_cast<double>(v));
      },
      value);
}

template <class Pairs>
auto* find_named(Pairs& pairs, std::string_view name) {
  for (auto& p : pairs)
    if (p.first == name) return &p;
  return static_cast<decltype(&pairs.front())>(nullptr);
}

}  // namespace

const ReportValue* ReportEvent::field(std::string_view name) const {
  for (const ReportField& f : fields)
    if (f.name == name) return &f.value;
  return nullptr;
}

double ReportEvent::number(std::string_view name) const {
  const ReportValue* v = field(name);
  if (!v || std::holds_alternative<std::string>(*v)) return std::numeric_limits<double>::quiet_NaN();
  return std::visit(
      [](const auto& x) -> double {
        if constexpr (std::is_same_v<std::decay_t<decltype(x)>, std::string>) return 0;
        else return static_cast<double>(x);
      },
      *v);
}

std::string describe(const ReportEvent& event) {
  std::string s = event.code;
  for (std::size_t i = 0; i < event.fields.size(); ++i)
    s += (i ? ", " : " (") + event.fields[i].name + "=" + value_text(event.fields[i].value);
  if (!event.fields.empty()) s += ")";
  return s;
}

void Report::add_stage(std::string name, double seconds) { stages.push_back({std::move(name), seconds}); }

double Report::stage_seconds(std::string_view name) const {
  double total = 0;
  for (const StageTime& s : stages)
    if (s.name == name) total += s.seconds;
  return total;
}

double Report::total_stage_seconds() const {
  double total = 0;
  for (const StageTime& s : stages) total += s.seconds;
  return total;
}

void Report::set_counter(std::string_view name, std::int64_t value) {
  if (auto* p = find_named(counters, name)) p->second = value;
  else counters.emplace_back(std::string(name), value);
}

void Report::add_counter(std::string_view name, std::int64_t delta) { set_counter(name, counter(name) + delta); }

std::int64_t Report::counter(std::string_view name) const {
  const auto* p = find_named(counters, name);
  return p ? p->second : 0;
}

void Report::set_metric(std::string_view name, double value) {
  if (auto* p = find_named(metrics, name)) p->second = value;
  else metrics.emplace_back(std::string(name), value);
}

double Report::metric(std::string_view name) const {
  const auto* p = find_named(metrics, name);
  return p ? p->second : std::numeric_limits<double>::quiet_NaN();
}

ReportEvent& Report::add_event(std::string code, std::vector<ReportField> fields) {
  events.push_back({std::move(code), std::move(fields)});
  log_info("  event: ", describe(events.back()));
  return events.back();
}

bool Report::has_event(std::string_view code) const { return find_event(code) != nullptr; }

std::size_t Report::count_events(std::string_view code) const {
  std::size_t n = 0;
  for (const ReportEvent& e : events) n += e.code == code;
  return n;
}

const ReportEvent* Report::find_event(std::string_view code) const {
  for (const ReportEvent& e : events)
    if (e.code == code) return &e;
  return nullptr;
}

ScopedStage::ScopedStage(Report* report, std::string name) : report_(report), name_(std::move(name)) {}

ScopedStage::~ScopedStage() {
  const double seconds = timer_.seconds();
  log_info("  ", name_, ": ", seconds, " s");
  if (report_) report_->add_stage(std::move(name_), seconds);
}

}  // namespace hairfab
