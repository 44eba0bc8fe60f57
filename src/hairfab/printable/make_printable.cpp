#include "hairfab/printable/make_printable.h"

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
  const TriMesh reconstructed = stage::reconstruct(used, head, options, r);
  TriMesh mesh = stage::rewrap(reconstructed, stage::repair(reconstructed, options, r), options, r);
  // The hair's own surface, kept to tell hair from head after the union.
  std::optional<TriMesh> hair_surface;
  if (options.merge_head) {
    hair_surface = mesh;
    mesh = stage::merge_head(*hair_surface, *head, r);
  }
  if (options.single_shell) mesh = stage::keep_largest_shell(std::move(mesh), r);
  stage::RemeshResult remeshed = stage::remesh(std::move(mesh), options, r.mm_per_unit, r);
  mesh = std::move(remeshed.mesh);
  stage::direction_field(mesh, used, hair_surface ? &*hair_surface : nullptr, r);
  mesh.unit = strands.unit;
  try {
    stage::check(mesh, std::move(remeshed.check), options, r);
  } catch (const NotPrintableError&) {
    r.total_seconds = total.seconds();
    throw;
  }
  stage::metrics(mesh, used, options, r);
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
  try {
    return run_stages(strands, head, resolved, r);
  } catch (const NotPrintableError&) {
    const std::optional<PrintableOptions> thicker = printable_stages::thin_retry_options(resolved, r);
    if (!thicker) throw;
    // The second run's report, with the first run's stages renamed
    // "first_<stage>" and its events kept before the retry's.
    PrintableReport first = std::move(r);
    r = PrintableReport{};
    for (const StageTime& s : first.run.stages) r.run.add_stage("first_" + s.name, s.seconds);
    r.run.events = std::move(first.run.events);
    r.run.add_event("wrap.thin_retry",
                    {{"offset_mm", *thicker->wrap.offset_mm}, {"thin_fraction", first.check.thin_fraction}});
    TriMesh mesh = run_stages(strands, head, *thicker, r);
    r.total_seconds += first.total_seconds;
    return mesh;
  }
}

}  // namespace hairfab
