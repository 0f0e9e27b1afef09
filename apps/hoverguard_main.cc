// hoverguard: the command-line front end. Flags are parsed here and nowhere else; every exit code
// comes from apps/exit_codes.h (the README's exit-code table).

#include <exception>
#include <iostream>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "apps/batch_command.h"
#include "apps/exit_codes.h"
#include "apps/paper_command.h"
#include "apps/replay_command.h"
#include "apps/run_command.h"
#include "apps/sweep_command.h"
#include "apps/world_command.h"

namespace {

// The subcommand called `name`, or nullptr.
const CLI::App* FindSubcommand(const CLI::App& app, const std::string& name) {
  for (const CLI::App* sub : app.get_subcommands({})) {
    if (sub->check_name(name)) return sub;
  }
  return nullptr;
}

// `hoverguard help [SUBCOMMAND]`: the usage of the program or of one subcommand, on stdout.
void AddHelpCommand(CLI::App& app, int& exit_code) {
  auto topic = std::make_shared<std::string>();
  CLI::App* help = app.add_subcommand("help", "Show the usage of hoverguard or of one subcommand");
  help->add_option("subcommand", *topic, "the subcommand to describe (all of them when omitted)");
  help->callback([&app, topic, &exit_code] {
    if (topic->empty()) {  // app.help() would describe the selected subcommand, `help` itself
      std::cout << app.get_formatter()->make_help(&app, app.get_name(), CLI::AppFormatMode::Normal);
      exit_code = hoverguard::exit_codes::kOk;
      return;
    }
    if (const CLI::App* sub = FindSubcommand(app, *topic)) {
      std::cout << sub->help(app.get_name());
      exit_code = hoverguard::exit_codes::kOk;
      return;
    }
    std::cerr << "error: help " << *topic << ": no such subcommand\n";
    exit_code = hoverguard::exit_codes::kBadInput;
  });
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"hoverguard: reactive collision avoidance for teleoperated VTOL aircraft",
               "hoverguard"};
  app.set_version_flag("--version", "hoverguard " HOVERGUARD_VERSION);
  app.option_defaults()->always_capture_default();  // every --help shows the defaults
  app.require_subcommand(1);
  app.footer(
      "Exit codes (every subcommand): 0 ok; 1 internal error (a bug); 2 bad input (command line, "
      "mission, world, profile, --out, journal); 3 --assert-no-collision: a run collided (or "
      "failed); 4 `run`: the run failed (diverged, bound_violated, exception); 5 an output file "
      "could not be written (disk full, I/O error). `hoverguard help SUBCOMMAND` for one "
      "subcommand's options.");
  int exit_code = hoverguard::exit_codes::kOk;
  hoverguard::AddPaperCommand(app, exit_code);
  hoverguard::AddWorldCommand(app, exit_code);
  hoverguard::AddRunCommand(app, exit_code);
  hoverguard::AddBatchCommand(app, exit_code);
  hoverguard::AddMergeCommand(app, exit_code);
  hoverguard::AddSweepCommand(app, exit_code);
  hoverguard::AddReplayCommand(app, exit_code);
  AddHelpCommand(app, exit_code);
  if (argc < 2) {  // no subcommand: show what there is
    std::cerr << app.help();
    return hoverguard::exit_codes::kBadInput;
  }
  // CLI11 would only say "A subcommand is required" for a misspelt one.
  if (argv[1][0] != '-' && FindSubcommand(app, argv[1]) == nullptr) {
    std::cerr << "error: " << argv[1] << ": no such subcommand (`hoverguard help` lists them)\n";
    return hoverguard::exit_codes::kBadInput;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0; CLI11's own codes for a bad command line (105 for a value
    // out of a set, 106 for a missing option, ...) become the table's kBadInput.
    const int cli_code = app.exit(e);
    return cli_code == 0 ? hoverguard::exit_codes::kOk : hoverguard::exit_codes::kBadInput;
  } catch (const std::exception& e) {
    const int code = hoverguard::exit_codes::ExitCodeFor(e);
    spdlog::error("{}{}", code == hoverguard::exit_codes::kInternalError ? "internal error: " : "",
                  e.what());
    return code;
  }
  return exit_code;
}
