#pragma once
// `hoverguard batch MISSION.yaml --runs N [--jobs J] [--seed S] [--out DIR] [--resume]
//                   [--assert-no-collision] [--junit FILE] [--shard K/M]` and
// `hoverguard merge DIR... --out DIR`: Monte Carlo over a mission (src/batch/batch_runner.h).

#include <CLI/CLI.hpp>

namespace hoverguard {

// Exit codes: 0 done, 2 bad input (nothing written), 3 a collision under --assert-no-collision.
void AddBatchCommand(CLI::App& app, int& exit_code);
void AddMergeCommand(CLI::App& app, int& exit_code);

}  // namespace hoverguard
