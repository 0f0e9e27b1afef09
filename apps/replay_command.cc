#include "apps/replay_command.h"

#include <cstdio>
#include <memory>
#include <string>

#include "apps/exit_codes.h"
#include "src/report/run_replay.h"

namespace hoverguard {

void AddReplayCommand(CLI::App& app, int& exit_code) {
  auto dir = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand(
      "replay", "Rebuild a run's 3D replay page (RUN_DIR/replay.html) from RUN_DIR/replay.json");
  cmd->footer("Exit codes: 0 written; 2 bad input (no replay.json, truncated or malformed); 5 the page could not be written.");
  cmd->add_option("run_dir", *dir, "a directory written by `hoverguard run --replay`")->required();
  cmd->callback([dir, &exit_code] {
    try {
      const ReplayCounts c = RebuildReplayPage(*dir);
      std::printf("wrote %s/replay.html: %ld frames, %ld scans, %ld planes, %ld obstacles "
                  "(%ld triangles drawn)\n",
                  dir->c_str(), c.frames, c.scans, c.planes, c.obstacles, c.triangles);
      exit_code = exit_codes::kOk;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "error: %s\n", e.what());
      exit_code = exit_codes::ExitCodeFor(e);
    }
  });
}

}  // namespace hoverguard
