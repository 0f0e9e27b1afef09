#pragma once
// `hoverguard replay RUN_DIR`: rebuilds RUN_DIR/replay.html from RUN_DIR/replay.json (written by
// `hoverguard run --replay`). Exit 0, or 2 with the file and the problem named for a directory
// without a replay or with a truncated or malformed one.

#include <CLI/CLI.hpp>

namespace hoverguard {

void AddReplayCommand(CLI::App& app, int& exit_code);

}  // namespace hoverguard
