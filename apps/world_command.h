#pragma once
// `hoverguard world FILE`: loads a world file and prints what it holds, and per object what the
// judge found at load (ground_truth.h): components, closed, consistently wound, flipped, trusted
// for the inside test, and which inside test it gets (closed, partial, none, below-sheet).

#include <CLI/CLI.hpp>

namespace hoverguard {

// Registers the subcommand on `app`; the callback runs it. `exit_code` receives its result:
// 0, or 2 when the file is refused (the message, naming the file, field and value, on stderr).
void AddWorldCommand(CLI::App& app, int& exit_code);

}  // namespace hoverguard
