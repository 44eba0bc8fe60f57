#include "hairfab/printable/make_printable.h"

#include <future>
#include <optional>
#include <utility>

#include "hairfab/printable/printable_stages.h"
#include "hairfab/util/options.h"
#include "hairfab/util/timer.h"

namespace hairfab {

void PrintableOptions::validate() const {
  validate_fields(*this);
  // What the ranges cannot say: the nested structs' own rules (each also
  // re-checks its ranges, cheaply), under their paths here.
  chen.validate("chen");
  wrap.validate("wrap");
  voxel.validate("voxel");
  sdf.validate("sdf");
  remeshing.validate("remeshing");
  repair.validate("repair");
  fidelity.validate("fidelity");
}

namespace {

// One run of the stages, in order, into r (which the caller reset).
TriMesh run_stages(const Strands& strands, const TriMesh* head, const PrintableOptions& options,
                   PrintableReport& r) {
  namespace stage = printable_stages;
  const Timer total;
  r.options = options;
  const Strands used = stage::prepare_input(strands, head, options, r);
  TriMesh mesh;
  // The hair's own surface, kept to tell hair from head after the union.
  std::optional<TriMesh> hair_surface;
  for (int join = 0;; ++join) {
    const TriMesh reconstructed = stage::reconstruct(used, head, r.options, r);
    mesh = stage::rewrap(reconstructed, stage::repair(reconstructed, r.options, r), r.options, r);
    if (options.merge_head) {
      hair_surface = mesh;
      mesh = stage::merge_head(*hair_surface, *head, r);
    }
    if (!options.single_shell) break;
    // One solid: pieces apart from the largest shell are joined to it by a
    // wrap with a larger alpha (gaps up to alpha are bridged) while they
    // hold more than kMaxDroppedArea of the surface, then dropped.
    const double apart = stage::area_outside_largest_shell(mesh);
    if (!(apart > stage::kMaxDroppedArea) || !stage::join_retry(r.options, apart, join, r)) break;
  }
  // The strands' point index (direction field, metrics) is built on the
  // second core while the remesher, which is sequential, runs.
  std::future<StrandPointIndex> index = std::async(std::launch::async, [&] { return StrandPointIndex(used); });
  if (options.single_shell) mesh = stage::keep_largest_shell(std::move(mesh), r);
  stage::RemeshResult remeshed = stage::remesh(std::move(mesh), r.options, r.mm_per_unit, r);
  mesh = std::move(remeshed.mesh);
  const StrandPointIndex used_index = index.get();
  stage::direction_field(mesh, used_index, hair_surface ? &*hair_surface : nullptr, r.options, r.mm_per_unit, r);
  mesh.unit = strands.unit;
  try {
    stage::check(mesh, std::move(remeshed.check), options, r);
  } catch (const NotPrintableError&) {
    r.total_seconds = total.seconds();
    throw;
  }
  stage::metrics(mesh, used, used_index, options, r);
  r.total_seconds = total.seconds();
  return mesh;
}

}  // namespace

TriMesh make_printable(const Strands& strands, const TriMesh* head, const PrintableOptions& options,
                       PrintableReport* report) {
  PrintableReport local;
  PrintableReport& r = report ? *report : local;
  r = PrintableReport{};
  const PrintableOptions resolved = printable_stages::resolve_options(options);
  // Earlier runs' stage names get these prefixes in the report.
  static constexpr const char* kRunPrefixes[] = {"first_", "second_"};
  PrintableOptions current = resolved;
  double earlier_seconds = 0;
  for (int retry = 0;; ++retry) {
    try {
      TriMesh mesh = run_stages(strands, head, current, r);
      r.total_seconds += earlier_seconds;
      return mesh;
    } catch (const NotPrintableError&) {
      const std::optional<PrintableOptions> thicker =
          retry < int(std::size(kRunPrefixes)) ? printable_stages::thin_retry_options(r.options, r) : std::nullopt;
      if (!thicker) {
        r.total_seconds += earlier_seconds;
        throw;
      }
      // The next run's report, with this run's stages renamed
      // "first_<stage>" (then "second_<stage>") and the events kept
      // before the retry's.
      PrintableReport failed = std::move(r);
      r = PrintableReport{};
      r.run.stages = std::move(failed.run.stages);
      for (StageTime& s : r.run.stages)
        if (s.name.rfind("first_", 0) != 0) s.name = kRunPrefixes[retry] + s.name;
      r.run.events = std::move(failed.run.events);
      r.run.add_event("wrap.thin_retry",
                      {{"offset_mm", *thicker->wrap.offset_mm}, {"thin_fraction", failed.check.thin_fraction}});
      earlier_seconds += failed.total_seconds;
      current = *thicker;
    }
  }
}

}  // namespace hairfab
