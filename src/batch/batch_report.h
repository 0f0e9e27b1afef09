#pragma once
// What `hoverguard batch` tells a person and a CI system about a finished batch: the lines naming
// each collided and failed run with its replay command, and the JUnit cases (junit_writer.h).

#include <string>
#include <vector>

#include "src/batch/batch_runner.h"
#include "src/batch/junit_writer.h"

namespace hoverguard {

// "run 17 [px4_cp]": how a run of a batch is named in its reports (the law always shown).
std::string RunName(const RunKey& run);

// "bound_violated at t = 0.2 s: ..." from a failed run's runs.jsonl line ("not completed" when it
// has no failure object).
std::string FailureText(const std::string& line);

// One line per collided run, then per failed run:
//   "collided: run 3 [hua]; replay: CMD" and "failed: run 5 [cbf] (FAILURE); replay: CMD".
std::string CollidedAndFailedLines(const BatchOptions& options, const BatchResult& result);

// One case per run, in result.runs' order: name RunName(run), classname the mission's name, time
// its wall time; a collided or failed run fails with the collision and/or failure and its replay
// command; system-out gives the seed and the minimum clearance.
std::vector<JUnitCase> BatchJUnitCases(const BatchOptions& options, const BatchResult& result);

}  // namespace hoverguard
