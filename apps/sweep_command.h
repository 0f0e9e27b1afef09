#pragma once
// `hoverguard sweep MISSION.yaml --runs N --out DIR [--vary FIELD=LIST|START:STOP:STEP]...
//                   [--jobs J] [--seed S] [--resume] [--shard K/M] [--force] [--bootstrap B]
//                   [--no-attribution]` and `hoverguard sweep-merge DIR... --out DIR`: safety
// envelopes over a grid of mission settings (src/batch/sweep_runner.h, README "Safety envelopes").

#include <CLI/CLI.hpp>

namespace hoverguard {

// Registers `sweep` and `sweep-merge`. Exit codes: 0 done, 2 bad input (nothing written).
void AddSweepCommand(CLI::App& app, int& exit_code);

}  // namespace hoverguard
