// hoverguard: the command-line front end. Flags are parsed here and nowhere else.

#include <exception>
#include <iostream>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "apps/batch_command.h"
#include "apps/paper_command.h"
#include "apps/replay_command.h"
#include "apps/run_command.h"
#include "apps/world_command.h"

int main(int argc, char** argv) {
  CLI::App app{"hoverguard: reactive collision avoidance for teleoperated VTOL aircraft"};
  app.require_subcommand(1);
  int exit_code = 0;
  hoverguard::AddPaperCommand(app, exit_code);
  hoverguard::AddWorldCommand(app, exit_code);
  hoverguard::AddRunCommand(app, exit_code);
  hoverguard::AddBatchCommand(app, exit_code);
  hoverguard::AddMergeCommand(app, exit_code);
  hoverguard::AddReplayCommand(app, exit_code);
  if (argc < 2) {  // no subcommand: show what there is
    std::cerr << app.help();
    return 2;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
  return exit_code;
}
