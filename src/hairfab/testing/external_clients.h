// Test helpers that ask real mesh tools about a file: PrusaSlicer (the
// slicer a print service or a user would load the mesh into) and ADMesh (the
// STL repair library PrusaSlicer and others build on). Tests use them to
// confirm that hairfab's printability verdicts agree with the tools people
// print with. Each helper returns nullopt when its program is not installed
// (tests then GTEST_SKIP), and throws hairfab::Error when the program ran but
// its output could not be understood.
//
// Both run headless: `prusa-slicer --info` prints a summary without creating
// a window (QT_QPA_PLATFORM=offscreen is set anyway, so that no display is
// ever looked for); admesh is a console program. One prusa-slicer --info
// call on a small file takes about 0.3 s (start-up dominates).
#pragma once

#include <array>
#include <cstdio>
#include <optional>
#include <sstream>
#include <string>

#include <sys/wait.h>

#include "hairfab/util/error.h"

namespace hairfab::testing {

// `s` as one word for /bin/sh: in single quotes, each ' written as '\''.
inline std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) {
    if (c == '\'')
      q += "'\\''";
    else
      q += c;
  }
  return q + "'";
}

struct CommandResult {
  int exit_code = -1;  // the program's exit status; -1 when it did not exit normally
  std::string output;  // its standard output
};

// Runs `command` with /bin/sh (popen) and collects its standard output.
// nullopt when popen itself fails.
inline std::optional<CommandResult> run_command(const std::string& command) {
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) return std::nullopt;
  CommandResult r;
  std::array<char, 4096> buf;
  std::size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) r.output.append(buf.data(), n);
  const int status = ::pclose(pipe);
  r.exit_code = status != -1 && WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

// Whether `program` is on the PATH.
inline bool program_available(const std::string& program) {
  const auto r = run_command("command -v " + shell_quote(program) + " >/dev/null 2>&1");
  return r && r->exit_code == 0;
}

// PrusaSlicer's verdict on a mesh file (stl, obj, 3mf, amf): `prusa-slicer
// --info PATH` prints "manifold = yes|no" (yes: every edge has two faces,
// after PrusaSlicer's own welding of coincident vertices). nullopt when
// prusa-slicer is not installed; throws hairfab::Error when it fails to load
// the file.
inline std::optional<bool> prusa_slicer_manifold(const std::string& mesh_path) {
  if (!program_available("prusa-slicer")) return std::nullopt;
  // stderr carries PrusaSlicer's trace log; `timeout` guards against a hang.
  const auto r = run_command("QT_QPA_PLATFORM=offscreen timeout 120 prusa-slicer --info " +
                             shell_quote(mesh_path) + " 2>/dev/null");
  if (!r) throw Error("prusa-slicer: could not start it for " + mesh_path);
  std::istringstream in(r->output);
  std::string line;
  std::optional<bool> manifold;
  while (std::getline(in, line)) {
    if (line.rfind("manifold = ", 0) != 0) continue;
    const std::string value = line.substr(11);
    if (value.rfind("yes", 0) == 0) {
      manifold = manifold.value_or(true);  // a multi-object file: all must be
    } else if (value.rfind("no", 0) == 0) {
      manifold = false;
    }
  }
  if (r->exit_code != 0 || !manifold)
    throw Error("prusa-slicer --info " + mesh_path + " exited with " +
                std::to_string(r->exit_code) + " and printed no 'manifold =' line");
  return manifold;
}

// What `admesh PATH` (no repair options: it checks and repairs in memory,
// writing nothing) reports for an STL file. Counts are from its "Original"
// column or its processing statistics.
struct AdmeshReport {
  long facets = 0;               // "Number of facets", as read
  long disconnected_facets = 0;  // "Total disconnected facets": facets with an open edge
  long parts = 0;                // "Number of parts" (after repair)
  long degenerate_facets = 0;
  long edges_fixed = 0;          // open edges closed by welding nearby vertices
  long facets_removed = 0;       // unconnected facets dropped
  long facets_added = 0;         // hole filling
  long facets_reversed = 0;      // wrongly oriented facets flipped
  long backwards_edges = 0;
  long normals_fixed = 0;        // stored facet normals that disagree with the winding
  double volume = 0.0;           // after repair

  // Nothing had to be repaired: closed (no disconnected facets, nothing
  // welded, removed or added), consistently and outwardly oriented, no
  // degenerate facets. normals_fixed does not count: it concerns only the
  // normal field stored in the STL, which many writers leave as zeros and
  // no slicer reads.
  bool clean() const {
    return disconnected_facets == 0 && degenerate_facets == 0 && edges_fixed == 0 &&
           facets_removed == 0 && facets_added == 0 && facets_reversed == 0 &&
           backwards_edges == 0;
  }
};

// Runs admesh on an STL file. nullopt when admesh is not installed; throws
// hairfab::Error when admesh fails (unreadable or not an STL file) or prints
// no "Number of facets" line.
inline std::optional<AdmeshReport> admesh_check(const std::string& stl_path) {
  if (!program_available("admesh")) return std::nullopt;
  const auto r = run_command("timeout 120 admesh " + shell_quote(stl_path) + " 2>&1");
  if (!r) throw Error("admesh: could not start it for " + stl_path);
  if (r->exit_code != 0)
    throw Error("admesh " + stl_path + " exited with " + std::to_string(r->exit_code) + ": " +
                r->output.substr(r->output.size() > 300 ? r->output.size() - 300 : 0));
  AdmeshReport rep;
  bool saw_facets = false;
  std::istringstream in(r->output);
  std::string line;
  // The first number after the first ':' of a line that starts with key.
  const auto value = [&](const char* key, auto& out) {
    if (line.rfind(key, 0) != 0) return false;
    const std::size_t colon = line.find(':');
    if (colon == std::string::npos) return false;
    std::istringstream v(line.substr(colon + 1));
    return static_cast<bool>(v >> out);
  };
  while (std::getline(in, line)) {
    if (value("Number of facets", rep.facets)) saw_facets = true;
    value("Total disconnected facets", rep.disconnected_facets);
    value("Degenerate facets", rep.degenerate_facets);
    value("Edges fixed", rep.edges_fixed);
    value("Facets removed", rep.facets_removed);
    value("Facets added", rep.facets_added);
    value("Facets reversed", rep.facets_reversed);
    value("Backwards edges", rep.backwards_edges);
    value("Normals fixed", rep.normals_fixed);
    if (value("Number of parts", rep.parts)) {
      // "Number of parts : 1        Volume   :  1000.000061"
      const std::size_t at = line.find("Volume");
      const std::size_t colon = at == std::string::npos ? at : line.find(':', at);
      if (colon != std::string::npos) std::istringstream(line.substr(colon + 1)) >> rep.volume;
    }
  }
  if (!saw_facets) throw Error("admesh " + stl_path + " printed no 'Number of facets' line");
  return rep;
}

}  // namespace hairfab::testing
