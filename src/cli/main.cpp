// hairfab: one binary, a command table. Exit codes: 0 success, 1 failure
// (bad file, algorithm failed), 2 usage error (bad flag or value).
#include <cstdio>
#include <iostream>

#include "command.h"
#include "hairfab/util/log.h"
#include "hairfab/util/progress.h"

namespace hairfab::cli {
namespace {

int print_version() {
  std::printf("hairfab %s\n", HAIRFAB_VERSION);
  return 0;
}

}  // namespace
}  // namespace hairfab::cli

int main(int argc, char** argv) {
  using namespace hairfab;
  using namespace hairfab::cli;
  CLI::App app{"hairfab: capture hair and fabricate it (printable hair meshes, stylization,\n"
               "multi-view capture, appearance). Run `hairfab help CMD` for a command's flags."};
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all", "Show the flags of every command");
  bool quiet = false, verbose = false;
  app.add_flag("-q,--quiet", quiet, "Only print errors; no progress bars");
  app.add_flag("-v,--verbose", verbose, "Print debug messages");
  app.fallthrough();

  std::function<int()> run;
  std::vector<Command> commands = all_commands();
  for (auto& c : commands) {
    CLI::App* sub = app.add_subcommand(c.name, c.summary);
    auto fn = c.setup(*sub);
    sub->callback([&run, fn] { run = fn; });
  }

  std::string help_topic;
  CLI::App* help = app.add_subcommand("help", "Describe a command's flags: hairfab help CMD");
  help->add_option("command", help_topic, "Command to describe");
  help->callback([&] {
    run = [&]() {
      if (help_topic.empty()) {
        // app.help() would describe the selected `help` subcommand itself.
        std::cout << app.get_formatter()->make_help(&app, "hairfab", CLI::AppFormatMode::Normal);
        return 0;
      }
      for (auto* s : app.get_subcommands({})) {
        if (s->get_name() == help_topic) {
          std::cout << s->get_formatter()->make_help(s, s->get_name(), CLI::AppFormatMode::Normal);
          return 0;
        }
      }
      std::cerr << "hairfab: unknown command '" << help_topic << "' (see hairfab help)\n";
      return 2;
    };
  });
  app.add_subcommand("version", "Print the version")->callback([&] { run = print_version; });

  // CLI11 reports an unknown command as "a subcommand is required"; name it.
  if (argc > 1 && argv[1][0] != '-') {
    std::string first = argv[1];
    bool known = first == "help" || first == "version";
    for (const auto& c : commands) known = known || c.name == first;
    if (!known) {
      std::cerr << "hairfab: unknown command '" << first << "' (see hairfab help)\n";
      return 2;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::string what = e.what();
    // One clear line, plus a hint for unknown commands.
    std::cerr << "hairfab: " << what;
    if (what.find("require") != std::string::npos || what.find("xtras") != std::string::npos)
      std::cerr << " (see hairfab help)";
    std::cerr << "\n";
    return 2;
  }
  set_log_level(verbose ? LogLevel::kDebug : quiet ? LogLevel::kError : LogLevel::kInfo);
  if (quiet) Progress::set_enabled(false);

  try {
    return run ? run() : 0;
  } catch (const UsageError& e) {
    std::cerr << "hairfab: " << e.what() << "\n";
    return 2;
  } catch (const InvalidArgument& e) {
    std::cerr << "hairfab: " << e.what() << "\n";
    return 2;
  } catch (const Error& e) {
    std::cerr << "hairfab: " << e.what() << "\n";
    return 1;
  } catch (const std::bad_alloc&) {
    std::cerr << "hairfab: out of memory\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "hairfab: internal error: " << e.what() << "\n";
    return 1;
  }
}
