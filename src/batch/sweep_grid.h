#pragma once
// The grid of `hoverguard sweep` (README, "Safety envelopes"): the axes given by the mission
// file's `sweep:` section and the --vary flags, their Cartesian product (the cells), and the
// mission and world of each cell. A cell is a paired batch: run i of every cell is
// MissionForBatchRun(CellMission(base, grid, c), S, i, law), whose draws depend on (S, i) only,
// so the cells' run i differ only in the swept values (a swept field's own batch variation is
// refused or switched off: SweepFieldNames() below).
//
// Fields (the name in `sweep:` and --vary; what it sets):
//   speed              pilot.speed [m/s] > 0 (careless pilot; replaces batch.pilot_speed)
//   density            density [1/m^2] >= 0 of every `forest` object of the world file
//   count              count (integer >= 0) of every `random_boxes` object of the world file
//   d_star, kappa_star avoidance d* [m] > 0, kappa* [1/s] > 0 (eq. (18)); read by law hua only
//   lidar_range_sigma  perception.lidar.noise.range_sigma [m] >= 0 (replaces batch.lidar_range_sigma;
//                      needs a cell flying lidar perception)
//   lidar_max_range    perception.lidar.max_range [m] > 0
//   wind_north, wind_east  the wind's NED x, y [m/s] (refused with batch.wind)
//   perception         lidar | oracle (replaces batch.perception)
//   law                the laws every index of every cell is flown with (batch.laws, paired)
// Values: a YAML sequence or a text "A,B,C" (a list) or "START:STOP:STEP" (inclusive, STEP > 0,
// START <= STOP). Cells are numbered with the last axis (in the order given) varying fastest;
// `law` is not a cell axis but the laws of every cell.

#include <cstdint>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "src/mission/mission_config.h"

namespace hoverguard {

// Bad sweep input: the message names the file or flag, the field and the value. Exit 2.
class SweepInputError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

struct SweepAxis {
  std::string field;                // one of SweepFieldNames()
  std::vector<std::string> values;  // as flown: numbers as "%.12g", names as given
  std::vector<double> numbers;      // the numeric fields' values (empty for perception, law)
  std::string origin;               // where it was given, for messages ("--vary speed=1:4:1")
};

const std::vector<std::string>& SweepFieldNames();
bool SweepFieldIsNumeric(const std::string& field);

// "FIELD=LIST|START:STOP:STEP" (--vary). Throws SweepInputError naming "--vary TEXT".
SweepAxis ParseVary(const std::string& text);
// The values of `field` from a text list or range; `origin` names it in messages.
SweepAxis ParseAxisValues(const std::string& field, const std::vector<std::string>& items,
                          const std::string& origin);

// A mission file's text split into the mission (the `sweep:` section's lines blanked, so the
// mission loader's line numbers stay right) and the section's axes (none when absent).
struct SweepMissionText {
  std::string mission_yaml;
  std::vector<SweepAxis> axes;
};
SweepMissionText SplitSweepSection(const std::string& text, const std::string& path);

struct SweepGrid {
  std::vector<SweepAxis> axes;    // the cell axes (not law), in order
  std::vector<std::string> laws;  // every cell's laws
  long CellCount() const;
  // The value of every axis in cell `cell` (field -> text), in axis order.
  std::vector<std::pair<std::string, std::string>> CellValues(long cell) const;
  // The index into axes[a].values of cell `cell`'s value.
  std::size_t ValueIndex(long cell, std::size_t a) const;
  const SweepAxis* Axis(const std::string& field) const;  // nullptr when not swept
};

// The grid of `base` (the mission without its sweep section): the file's axes with the --vary
// axes added (a --vary of a field the file sweeps replaces it). Refused (SweepInputError naming
// the origin, the field and the value): no axis and no law list; a field twice; a field the
// mission cannot vary that way (speed without a careless pilot, density without a forest,
// wind with batch.wind, lidar_range_sigma with no cell in lidar mode); a field a law of the
// grid does not read (d_star, kappa_star: hua only).
SweepGrid MakeSweepGrid(const MissionConfig& base, const std::vector<SweepAxis>& file_axes,
                        const std::vector<SweepAxis>& vary_axes);

// Cell `cell`'s base mission: `base` with the cell's values set (and batch.laws = grid.laws).
// Throws SweepInputError naming the cell's values for a mission they make invalid.
MissionConfig CellMission(const MissionConfig& base, const SweepGrid& grid, long cell);

// The world file's text with the cell's world fields (density, count) set, or nullopt when the
// grid sweeps none. Throws SweepInputError when the world file cannot be read or has no object
// of the swept type.
std::optional<std::string> CellWorldYaml(const MissionConfig& base, const SweepGrid& grid,
                                         long cell);

}  // namespace hoverguard
