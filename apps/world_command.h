#pragma once
// `hoverguard world FILE`: loads a world file and prints what it holds.

#include <CLI/CLI.hpp>

namespace hoverguard {

// Registers the subcommand on `app`; the callback runs it. `exit_code` receives its result:
// 0, or 2 when the file is refused (the message, naming the file, field and value, on stderr).
void AddWorldCommand(CLI::App& app, int& exit_code);

}  // namespace hoverguard
