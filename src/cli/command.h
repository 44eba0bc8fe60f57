// The command table of the `hairfab` binary (COLMAP's exe/colmap.cc model):
// each subcommand lives in its own file, registers its flags into an options
// struct and returns a function that calls the library.
#pragma once

#include <CLI/CLI.hpp>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "hairfab/core/image.h"
#include "hairfab/core/strands.h"
#include "hairfab/core/trimesh.h"
#include "hairfab/io/mesh_io.h"
#include "hairfab/io/strand_io.h"
#include "hairfab/util/error.h"
#include "hairfab/util/log.h"

namespace hairfab::cli {

// A usage error detected after parsing (exit code 2), e.g. conflicting flags.
class UsageError : public Error {
 public:
  explicit UsageError(const std::string& what) : Error(what) {}
};

struct Command {
  std::string name;
  std::string summary;
  // Adds the subcommand's flags to `app`; the returned function runs it and
  // returns the exit code.
  std::function<std::function<int()>(CLI::App& app)> setup;
};

// All commands, in the order `hairfab help` lists them.
std::vector<Command> all_commands();

// Per-command registration functions (one file each).
Command make_info_command();
Command make_convert_command();
Command make_resample_command();
Command make_smooth_command();
Command make_subsample_command();
Command make_filter_command();
Command make_transform_command();
Command make_autofix_command();
Command make_penetration_command();
Command make_tubify_command();
Command make_check_command();
Command make_printable_command();
Command make_compare_command();
Command make_generate_command();
Command make_render_command();
Command make_demo_command();
Command make_capture_command();
Command make_stylize_command();
Command make_stylize_image_command();
Command make_orient_command();
Command make_mvs_command();
Command make_appearance_command();

// Shared flag helpers ------------------------------------------------------

// How strands are read, for every command that reads them: --from (the
// format, overriding the extension), --points-per-strand (point lists
// without strand structure) and --tfx-follow-hairs (the guides of TressFX
// text files).
struct StrandReadFlags {
  std::string from;
  std::size_t points_per_strand = 0;  // 0: point lists are an error
  bool tfx_follow_hairs = false;
  void add(CLI::App& app, const std::string& from_help = "Input format, overriding the extension "
                                                         "(data|hair|tfx|bin|ply|obj|npy)");
  Strands read(const std::filesystem::path& path) const;
};

// Input strands: the positional path and the read flags.
struct StrandInput {
  std::string path;
  StrandReadFlags flags;
  void add(CLI::App& app, const std::string& description = "input strand file");
  Strands read() const { return flags.read(path); }
};

// Output strands: -o PATH, --to FORMAT, --ascii.
struct StrandOutput {
  std::string path;
  std::string to;
  bool ascii = false;
  void add(CLI::App& app, bool required = true);
  void write(const Strands& strands) const;
};

std::optional<io::StrandFormat> strand_format_flag(const std::string& value, const std::string& flag);
std::optional<io::MeshFormat> mesh_format_flag(const std::string& value, const std::string& flag);

// Parses "x,y,z" (flag names the option in errors).
Eigen::Vector3d parse_vec3(const std::string& text, const std::string& flag);

// Parses a length at print size such as "200mm", "20cm", "0.8" (a bare
// number is millimetres) into millimetres; must be finite and > 0.
// Throws UsageError naming the flag.
double parse_length_mm(const std::string& text, const std::string& flag);

// Logs one line to stderr unless --quiet.
void say(const std::string& message);

}  // namespace hairfab::cli
