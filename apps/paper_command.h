#pragma once
// `hoverguard paper [sim1|sim2a|sim2b|sim3|all] --out DIR`: Section V reproduced.

#include <CLI/CLI.hpp>

namespace hoverguard {

// Registers the subcommand on `app`; the callback runs it. `exit_code` receives its result.
void AddPaperCommand(CLI::App& app, int& exit_code);

}  // namespace hoverguard
