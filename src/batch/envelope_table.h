#pragma once
// The safety envelope of a sweep (README, "Safety envelopes"), from its runs.jsonl lines:
//   envelope.csv   one row per (cell, law): cell, law, the swept values, v_lim_mps (the braking
//                  envelope's MaxSafeStickSpeed of the cell's mission, control/braking_envelope.h),
//                  runs, collisions, collision_rate with its Wilson 95 % interval, failures (runs
//                  with a "failure"), diverged (kind diverged or bound_violated), min clearance
//                  min/p1/p5/p50, goal_rate, time_to_goal p50, intervention_fraction mean, and the
//                  collisions attributed to perception and to control (sweep_runner.h);
//   envelope.json  the same rows ("cells") and the critical speeds ("critical_speeds": per law
//                  and setting of the other axes, critical_speed.h, the 1 % and 50 % crossings
//                  with their bootstrap intervals, compared with v_lim, the logistic fit's
//                  deviance test, and each level's bracket by the cells alone);
//   envelope.png   the collision rate against the speed axis with the Wilson intervals (one
//                  panel per value of the first other axis, one curve per law and setting) and
//                  v_lim drawn as a vertical line.
// The statistics are those of `hoverguard batch` (batch_summary.h's by_law group of the cell's
// lines), so a cell of a sweep reads like a batch. Everything depends only on the lines, the grid
// and the seed: the files are byte-identical whatever --jobs, resumes or shards.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "src/batch/runs_journal.h"
#include "src/batch/sweep_grid.h"

namespace hoverguard {

struct EnvelopeInput {
  const SweepGrid* grid = nullptr;
  std::vector<double> v_lim_mps;  // per cell
  std::string mission_path;
  std::uint64_t seed = 1;         // the sweep's; the bootstrap seeds derive from it
  long runs_per_cell = 0;         // expected runs of each (cell, law)
  int bootstrap = 1000;
};

struct Envelope {
  std::string csv, json;
  std::string text;  // the critical speeds, for the terminal
};

// `lines`: the sweep's journal lines by key. Throws std::runtime_error for a line that is not a
// run summary.
Envelope BuildEnvelope(const EnvelopeInput& input, const std::map<RunKey, std::string>& lines);

// Writes DIR/envelope.csv, DIR/envelope.json (atomically) and DIR/envelope.png (figure_writer.h).
void WriteEnvelope(const std::string& dir, const EnvelopeInput& input, const Envelope& envelope);

}  // namespace hoverguard
