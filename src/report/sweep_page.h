#pragma once
// DIR/report.html of a sweep (README, "Safety envelopes"): one self-contained page (no server,
// no network) drawn from envelope.json (src/batch/envelope_table.h): the critical speeds with
// their bootstrap intervals against v_lim, one chart per setting of the axes other than speed
// (collision rate against stick speed with the Wilson 95 % bars, one curve per law, v_lim
// drawn), the cells' table (sortable by any column) and links to the replays written beside it.
// Its script (src/report/assets/sweep.js) writes a self-test JSON into <pre id="hg-selftest">
// like the batch report's (batch_page.h).

#include <map>
#include <string>
#include <vector>

#include "src/batch/runs_journal.h"
#include "src/batch/sweep_grid.h"

namespace hoverguard {

struct SweepReplayLink {
  long cell = 0;
  long index = 0;
  std::string law;
  std::string reason;  // e.g. "first collision at 6 m/s"
  std::string href;    // relative to report.html
};

// The runs worth a replay: on every curve of the envelope (a law and a setting of the axes other
// than speed; without a speed axis, a law and a cell) its first collision, the collided run of
// smallest index in the slowest cell where the law collided; in the order of the grid's laws,
// then of the settings' first cells. At most `limit` of them. Throws std::invalid_argument for a
// line that is not a run's JSON.
std::vector<SweepReplayLink> SelectSweepRunsToReplay(const SweepGrid& grid,
                                                     const std::map<RunKey, std::string>& lines,
                                                     std::size_t limit = 40);

// The page. `title`: what the sweep flew (mission, seed, runs per cell); `envelope_json`:
// envelope.json's text.
std::string SweepPageHtml(const std::string& title, const std::string& envelope_json,
                          const std::vector<SweepReplayLink>& replays);

}  // namespace hoverguard
